"""A segmenter that runs several and keeps the one whose map holds together best.

Each candidate's class map goes through the graph stages (no OCR) and is scored by how well its map
holds together: the spaces in its largest set joined by doors, less ``isolated_weight`` for each
space cut off from that set and ``excess_weight`` for each door beyond one per space, the whole
scaled down by the share of the enclosed space that its largest space holds — a segmenter that
misreads a drawing style leaves rooms merged into one (walls missed), leaking outside or cut off,
invents spaces no door reaches (hatching read as rooms), or marks doors twice and doors into
pockets, each false space then joined and counted. Within ``margin`` of the best, the earlier
candidate wins; an empty map never does, unless all are. The rule was chosen on tuning plans only
(``benchmarks/chooser.py``): classical first (it is exact on the drawings it knows), the isolation
weight 0.5, the lumping weight 1, a margin of 0.1; the excess weight 1 later (2026-12-25,
``benchmarks/results/chooser_auto.md``: every candidate's map of 119 tuning plans, varied seeds 5000
and 6000, presets seed 9600, every fourth R3D train plan, every fourth of CVC-FP's training families;
0.75-1.0 best, and one door per space rather than 0.9 or 1.1): synthetic door FP 96 -> 58 of 944,
doors 865 -> 871, rooms 882 -> 884 of 918 (FP 22 -> 16); R3D train rooms 403 -> 405 of 455, doors
376 -> 369 of 440; CVC-FP's 18 unchanged.

The network also runs at other sizes, since no one size reads every plan best: large scans are read
at 1300 px a side as well as at the network's 2048, small plans at 1000 px as well as at its 800
(``map_max_side``, ``map_min_side``). Chosen on tuning plans (``benchmarks/auto_candidates.py``,
``benchmarks/results/auto_candidates.md``): 61 CVC-FP training-family plans rooms 67.8 -> 71.7 %,
58 R3D train plans 83.7 -> 86.6 %. A plan whose lines are faint (a light grey scan, a CAD render of
hairlines on room fills) is also read with them darkened against the fill or paper each lies on
(``map_darken_ink``), and so again a pixel bolder (``map_bolder``: hairlines gain, lines thick already
lose): on real-dev's light grey CubiCasa scan the first makes the map, and on 10 faint synthetic tuning
plans (varied seed 5000) the two raised rooms 112 -> 142 of 151.

Last, classical's and the network's class maps are read together (``UNIONS``, ``union_classes``):
the walls of both, the doors of both. Where classical reads thin walls that the network misses and
the network marks doors that classical cannot see, neither map alone holds together and their union
does; but it also takes both candidates' misreadings (fixtures and text read as walls), so it is
kept only where it beats the kept candidate's map by ``union_margin`` 0.5 (0.1, the candidates'
margin: CVC-FP's first 12 training plans room FP 25.0 -> 53.8 %). Tuning plans, against no union:
the synthetic 36 rooms 96.0 -> 97.3 %, doors 95.4 -> 96.8 %, door FP 4.7 -> 4.0 % (kept on 1 plan);
R3D train's 58 rooms 86.6 -> 87.5 %, doors 84.8 -> 85.9 %, FP 8.1 / 13.3 -> 9.2 / 14.1 % (kept on 4);
CVC-FP's first 12 unchanged (kept on none).

The kept map then has the doors drawn as a swing arc on an unbroken wall line marked
(:func:`~floortopo.segment.swing_doors.mark_swing_doors`), which the network often reads as wall.
Chosen on tuning plans (varied seed 6000, 8 plans of each wall family, OCR off): doors 974 -> 989 of
1036, false doors 28 -> 27; on their truth masks with those doors made wall, 20 of 21 come back (filled,
outline, hairline and grey plans 0-3); hospital presets seeds 8000 and 9600 (20 plans) unchanged once the
arcs of doors drawn in a gap were told apart; real-dev's cubi3 keeps its balcony (a door marked thin);
R3D train (90 plans) 1 false door more of 135, CVC-FP's training families (29 plans) unchanged. Held
out (measured once): ``topology.md``'s seed 777 rows grey doors 93.3 -> 97.3 %, outline 92.7 -> 95.1 %,
faint 80.0 -> 83.6 %, every other row (hospital, R3D test, CVC-FP validation) the same;
``door_looks.md``'s 30 seed 777 plans online doors 29 -> 30 of 37.

Pixels (``segment``) are another matter: on every tuning set the network's pixels beat classical's,
at the 512 protocol and at native size, even on plans where classical's map is the better one (a
map needs the walls closed, a pixel score rewards their exact extent; ``chooser_pixels.md``). So
``segment`` returns the network's pixels, and only maps are chosen.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from ..graph.topology import GraphOptions, build_map, read_spaces
from .base import Segmenter
from .swing_doors import mark_swing_doors


#: classical first (exact on the drawings it knows), then unet at its own map size, unet with large
#: plans read at 1300 px and small ones at 1000 px, and unet with faint ink darkened, as it stands and a
#: pixel bolder (where a candidate's map would be unet's own, as within those sizes and on plans drawn in
#: dark ink, it is made once)
CANDIDATES = ("classical", "unet", ("unet", {"map_max_side": 1300}), ("unet", {"map_min_side": 1000}),
              ("unet", {"map_darken_ink": True}), ("unet", {"map_darken_ink": True, "map_bolder": True}))
#: maps made of two candidates' class maps at once (see union_classes), after the candidates: where
#: classical reads thin walls the network misses and the network doors classical cannot see, each
#: mends the other's map
UNIONS = (("classical", "unet(map_max_side=1300)"),)
#: the kept map's spaces are held for the pipeline's builds (see AutoSegmenter.chosen_spaces) on plans of
#: at most this many pixels: a 1 MP plan's map then costs one reading of its spaces fewer (0.1 s of 3.5);
#: on a 42 MP scan it saved 4 s of 118 but raised the peak by 0.3 GB, which a 65 MP sheet (3.9 GB peak)
#: cannot spare under the 4 GB bound; nor are the kept map's swing arcs on unbroken walls looked for
#: there (mark_swing_doors labels the plan's strokes, 4 bytes a pixel more; not measured on such a sheet)
HELD_PIXELS = 16_000_000


class AutoSegmenter(Segmenter):
    """Parameters
    ----------
    candidates : tuple
        In order of preference, each a segmenter's name, a ``(name, params)`` pair (named
        ``name(key=value, ...)`` in ``last_choice``) or a segmenter. Candidates that would make the
        same map of a plan (:meth:`~floortopo.segment.base.Segmenter.map_key`) make it once.
    margin : float
        A later candidate's score must exceed the best earlier one's by ``margin`` times its size.
    isolated_weight : float
        What each space that no door joins to the rest costs a map's score.
    lumped_weight : float
        How much a map's score loses, as a share of itself, per share of the enclosed space that its
        largest space holds.
    excess_weight : float
        What each door a map has beyond one per space costs its score: a network that marks a door
        twice, or doors into pockets it reads as spaces, earns a joined space for each false one.
    pixels : str or None
        The name of the candidate whose pixels :meth:`segment` returns; None: the one whose map is kept.
    unions : tuple or None
        Pairs of candidates' names (as in ``last_choice``) whose class maps together (:func:`union_classes`)
        make one more map, named ``"a + b"``; None: those of :data:`UNIONS` whose two candidates are
        among ``candidates``.
    union_margin : float
        A union's map must beat the candidate's map kept by ``union_margin`` times its size: its
        walls are both candidates', and so are the fixtures and text each read as walls.
    """

    name = "auto"
    description = ("Runs classical and unet (unet at more than one size, and with faint ink darkened), and reads "
                   "classical's and unet's together, and keeps the map that holds together best; pixels are unet's.")

    def __init__(self, *, candidates: tuple = CANDIDATES, margin: float = 0.1, isolated_weight: float = 0.5,
                 lumped_weight: float = 1.0, excess_weight: float = 1.0, pixels: str | None = "unet",
                 unions: tuple | None = None, union_margin: float = 0.5):
        self.candidates = candidates
        self.margin = margin
        self.isolated_weight = isolated_weight
        self.lumped_weight = lumped_weight
        self.excess_weight = excess_weight
        self.pixels = pixels
        self.unions = unions
        self.union_margin = union_margin
        self._segmenters = None
        self._chosen = None  # (class map, its spaces) of the map kept last: see chosen_spaces
        self.last_choice = None  # the name of the candidate the last plan's pixels or map came from

    def _built(self) -> list:
        if not isinstance(self.candidates, (list, tuple)) or not self.candidates:
            raise ConfigError(f"The 'candidates' parameter of AutoSegmenter must be a non-empty list of segmenters. "
                              f"Got {self.candidates!r} instead.")
        for key in ("margin", "isolated_weight", "lumped_weight", "excess_weight", "union_margin"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
                raise ConfigError(f"The '{key}' parameter of AutoSegmenter must be a number >= 0. "
                                  f"Got {value!r} instead.")
        if self._segmenters is None:
            self._segmenters = [_candidate(c) for c in self.candidates]
            for i, (_, seg) in enumerate(self._segmenters):  # one network in memory for several candidates
                for _, earlier in self._segmenters[:i]:
                    if seg.share_network(earlier):
                        break
        names = [name for name, _ in self._segmenters]
        if self.pixels is not None and self.pixels not in names:
            raise ConfigError(f"The 'pixels' parameter of AutoSegmenter must be None or one of the candidates' names "
                              f"{names}. Got {self.pixels!r} instead.")
        self._unions(names)
        return self._segmenters

    def _unions(self, names: list) -> tuple:
        """The pairs of candidates (by ``names``) whose class maps are read together: ``unions``, or
        those of :data:`UNIONS` whose two candidates are among ``names``."""
        unions = tuple(u for u in UNIONS if set(u) <= set(names)) if self.unions is None else self.unions
        if not isinstance(unions, (list, tuple)) or \
                not all(isinstance(u, (list, tuple)) and len(u) == 2 and set(u) <= set(names) for u in unions):
            raise ConfigError(f"The 'unions' parameter of AutoSegmenter must be a list of pairs of the candidates' "
                              f"names {names}. Got {self.unions!r} instead.")
        return tuple(tuple(u) for u in unions)

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        """The ``pixels`` candidate's own segmentation, or (``pixels=None``) the kept map's candidate's."""
        built = dict(self._built())
        if self.pixels is None:
            parts = self._choose(rgb)[0]
        else:
            self.last_choice, parts = self.pixels, (self.pixels,)
        # prepared already: see _choose
        pixels = [built[name]._checked(rgb, built[name]._segment, prepared=True) for name in parts]
        return pixels[0] if len(pixels) == 1 else union_classes(*pixels)

    def _map_segment(self, rgb: np.ndarray) -> np.ndarray:
        return self._choose(rgb)[1]

    def _choose(self, rgb: np.ndarray) -> tuple[tuple, np.ndarray]:
        """(names of the candidate kept, or of a union's two, and its class map for maps). The kept map's
        spaces are held for :meth:`chosen_spaces`; only the best map's so far are held at any time
        (4 bytes a pixel), and none of a plan over :data:`HELD_PIXELS`."""
        from ..graph.plausibility import map_features

        built = self._built()
        made = {}  # map_key -> (class map, its features): candidates that make the same map make it once
        outcomes, held = [], {}  # held: outcome index -> its spaces, the best map's so far only
        weights = dict(isolated_weight=self.isolated_weight, lumped_weight=self.lumped_weight,
                       excess_weight=self.excess_weight)
        hold = rgb.shape[0] * rgb.shape[1] <= HELD_PIXELS

        def scored(classes):
            """Its map's features, and its spaces where they are held."""
            spaces = read_spaces(classes) if hold else None  # None: build_map reads them, no copy
            return map_features(build_map(classes, spaces=spaces)), spaces

        for i, (_, seg) in enumerate(built):
            key = seg.map_key(rgb)
            key = i if key is None else key
            if key not in made:
                # ``rgb`` came through this segmenter's own _checked: on light paper and upright already
                classes = seg._checked(rgb, seg._map_segment, prepared=True)
                features, held[i] = scored(classes)
                made[key] = classes, features
            outcomes.append(made[key])
            k = kept_candidate([f for _, f in outcomes], **weights, margin=self.margin)
            held = {j: s for j, s in held.items() if outcomes[j][0] is outcomes[k][0]}
        names = [name for name, _ in built]
        pairs = self._unions(names)
        parts = [(name,) for name in names] + list(pairs)
        for a, b in pairs:  # a union must beat the candidate kept by union_margin
            classes = union_classes(outcomes[names.index(a)][0], outcomes[names.index(b)][0])
            features, spaces = scored(classes)
            outcomes.append((classes, features))
            if kept_candidate([outcomes[k][1], outcomes[-1][1]], **weights, margin=self.union_margin):
                k, held = len(outcomes) - 1, {len(outcomes) - 1: spaces}
        self.last_choice = " + ".join(parts[k])
        classes = outcomes[k][0]
        # doors drawn as an arc on an unbroken wall line (not on sheets over HELD_PIXELS: see there)
        swung = mark_swing_doors(classes, rgb) if hold else classes
        if swung is not classes:
            classes, held = swung, {}  # its spaces are read again
        self._chosen = (classes.copy(), next(iter(held.values()))) if hold and held else None
        return tuple(parts[k]), classes

    def chosen_spaces(self, classes: np.ndarray, options: GraphOptions):
        """The spaces of the kept map, read while choosing it (default options), where ``classes`` is
        that map; handed over once."""
        chosen, self._chosen = self._chosen, None
        if chosen is None or options != GraphOptions() or not np.array_equal(chosen[0], classes):
            return None  # (a plan turned upright comes back turned, its spaces with it: read again)
        return chosen[1]


def union_classes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """One class map of two of the same plan: wall where either has wall, door where either has a
    door (over the other's wall: a doorway one of them bridged), window where ``a`` has one and
    neither a door."""
    from ..classes import DOOR, WALL, WINDOW

    door = (a == DOOR) | (b == DOOR)
    out = np.where((a == WALL) | (b == WALL), WALL, 0).astype(a.dtype)
    out[(a == WINDOW) & ~door] = WINDOW
    out[door] = DOOR
    return out


def _candidate(spec) -> tuple:
    """(name, segmenter) of one of ``candidates``: a name, a ``(name, params)`` pair or a segmenter."""
    from . import create_segmenter

    if isinstance(spec, Segmenter):
        return spec.name, spec
    if isinstance(spec, str):
        name, params = spec, {}
    elif isinstance(spec, (list, tuple)) and len(spec) == 2:
        name, params = spec
    else:
        name = params = None
    if not isinstance(name, str) or name == "auto" or not isinstance(params, dict):
        raise ConfigError(f"Each of AutoSegmenter's 'candidates' must be a segmenter's name (not 'auto'), a "
                          f"(name, params) pair or a segmenter. Got {spec!r} instead.")
    label = f"{name}({', '.join(f'{k}={v!r}' for k, v in params.items())})" if params else name
    return label, create_segmenter(name, **params)


def kept_candidate(features, *, isolated_weight: float, lumped_weight: float, excess_weight: float,
                   margin: float) -> int:
    """Which of the candidates, given as their maps' :func:`~floortopo.graph.plausibility.map_features` in
    order of preference, auto keeps. A map's score is ``joined - isolated_weight * (spaces - joined)
    - excess_weight * max(0, doors - spaces)``, less ``lumped_weight`` times the share of the enclosed
    space its largest space holds of that score's size; a later candidate must beat the best earlier
    one by ``margin`` times its size. A map with no space at all is kept only where every candidate's
    is empty: a map of rooms that no door joins scores below zero, and lost to an empty one."""
    best = None
    for k, f in enumerate(features):
        if not f["spaces"]:
            continue
        score = f["joined"] - isolated_weight * (f["spaces"] - f["joined"])
        score -= excess_weight * max(0, f["doors"] - f["spaces"])
        score -= lumped_weight * f["largest"] * abs(score)
        if best is None or score > best[0] + margin * abs(best[0]) + 1e-9:
            best = (score, k)
    return best[1] if best else 0
