"""Plan geometry shared by both styles: spaces, corridor networks, doors, windows, entrances.

A layout is pure geometry (shapely polygons in pixel coordinates); :mod:`.render` draws it.
Space polygons tile the building and meet on wall centre-lines; every opening sits on one
straight piece of wall shared by its spaces (or by a space and the outside).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from shapely import ops
from shapely.geometry import LineString, Point, Polygon, box

MIN_SEGMENT_MARGIN = 6  # px kept between an opening and the end of its wall piece, beyond the wall thickness


@dataclass
class Space:
    kind: str  # "room" or "corridor"
    polygon: Polygon
    type: str
    name_lines: list = field(default_factory=list)  # the name as drawn, one string per line
    number: str | None = None
    extra_lines: list = field(default_factory=list)  # dimension / area text drawn below the name

    @property
    def name(self) -> str | None:
        return " ".join(self.name_lines) if self.name_lines else None


@dataclass
class Opening:
    kind: str  # "door", "window" or "entrance"
    centre: np.ndarray  # (x, y) on the wall centre-line
    along: np.ndarray  # unit vector along the wall
    width: float
    spaces: tuple  # indices into Layout.spaces (one for exterior openings)
    symbol: str = "bare"  # swing, double, sliding, bare, window
    swing_into: int | None = None  # index of the space a swing door opens into


@dataclass
class CorridorNetwork:
    """Corridor centre-lines: nodes (x, y) and edges (i, j, width)."""

    nodes: list
    edges: list

    def node_width(self, i: int) -> float:
        return max(w for a, b, w in self.edges if i in (a, b))

    def degree(self, i: int) -> int:
        return sum(i in (a, b) for a, b, _ in self.edges)

    def polygon(self):
        """Union of one rectangle per edge: square caps at dead ends, flush at junctions."""
        rects = []
        for a, b, w in self.edges:
            pa, pb = np.array(self.nodes[a], float), np.array(self.nodes[b], float)
            u = (pb - pa) / np.linalg.norm(pb - pa)
            ea = w / 2 if self.degree(a) == 1 else self._join_reach(a, (a, b))
            eb = w / 2 if self.degree(b) == 1 else self._join_reach(b, (a, b))
            rects.append(_band(pa - u * ea, pb + u * eb, w))
        return ops.unary_union(rects)

    def _join_reach(self, i: int, own) -> float:
        others = [w for a, b, w in self.edges if i in (a, b) and (a, b) != own]
        return max(others) / 2 if others else 0.0


def _band(p: np.ndarray, q: np.ndarray, width: float) -> Polygon:
    u = (q - p) / np.linalg.norm(q - p)
    n = np.array([-u[1], u[0]]) * width / 2
    return Polygon([p + n, q + n, q - n, p - n])


@dataclass
class Layout:
    width: int
    height: int
    wall: int  # wall thickness, px
    spaces: list
    corridors: CorridorNetwork | None
    openings: list = field(default_factory=list)
    railings: list = field(default_factory=list)  # indices of spaces drawn with thin railings (balconies)
    exterior: float | None = None  # outer wall thickness, px, where it differs from ``wall``
    min_door_depth: float | None = None  # px; openings in thinner walls are labelled this deep across them

    def thickness_of(self, op: "Opening") -> float:
        """The thickness of the wall an opening is in: exterior openings join one space only."""
        return self.exterior if (self.exterior is not None and len(op.spaces) == 1) else self.wall

    def outline(self):
        return ops.unary_union([s.polygon for s in self.spaces])

    def all_reachable(self) -> bool:
        """Whether every space can be reached from the entrance's space through doors."""
        starts = [o.spaces[0] for o in self.openings if o.kind == "entrance"]
        linked = {frozenset(o.spaces) for o in self.openings if o.kind == "door"}
        return bool(starts) and len(_reach(starts[:1], linked)) == len(self.spaces)


# -- shared walls --------------------------------------------------------------------------------


def straight_pieces(geom) -> list[tuple[np.ndarray, np.ndarray]]:
    """Straight (start, end) pieces of a line-ish shapely geometry, longest first."""
    lines = []
    for part in getattr(geom, "geoms", [geom]):
        if isinstance(part, LineString) and part.length > 0:
            lines.append(part)
        elif hasattr(part, "geoms"):
            lines += [g for g in part.geoms if isinstance(g, LineString) and g.length > 0]
    if not lines:
        return []
    merged = ops.linemerge(lines) if len(lines) > 1 else lines[0]
    pieces = []
    for line in getattr(merged, "geoms", [merged]):
        coords = np.asarray(line.coords, float)
        start = coords[0]
        for k in range(1, len(coords)):
            d0 = coords[k] - start
            nxt = coords[k + 1] if k + 1 < len(coords) else None
            if nxt is not None and abs(_cross(d0, nxt - coords[k])) < 1e-6 * max(1.0, np.dot(d0, d0)):
                continue  # collinear: the straight piece goes on
            pieces.append((start.copy(), coords[k].copy()))
            start = coords[k]
    return sorted(pieces, key=lambda s: -np.linalg.norm(s[1] - s[0]))


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def shared_pieces(a: Polygon, b: Polygon):
    inter = a.boundary.intersection(b.boundary)
    return straight_pieces(inter)


def exterior_pieces(space: Polygon, outline) -> list:
    return straight_pieces(space.boundary.intersection(outline.boundary))


def place_on_piece(rng, piece, width: float, wall: int, *, where: str = "any", taken=()):
    """Centre and direction of an opening ``width`` wide on ``piece``, clear of its ends and ``taken``.

    ``taken`` holds (centre, width) of openings already placed; only those on this wall line count.
    """
    p, q = piece
    length = float(np.linalg.norm(q - p))
    margin = wall + MIN_SEGMENT_MARGIN
    free = length - 2 * margin - width
    if free < 0:
        return None
    u = (q - p) / length
    n = np.array([-u[1], u[0]])
    for attempt in range(12):
        if where == "end" and attempt < 6:
            t = margin + width / 2 + rng.uniform(0, min(free, 2 * wall + 10))
            if rng.random() < 0.5:
                t = length - t
        else:
            t = margin + width / 2 + rng.uniform(0, free)
        centre = p + u * t
        if all(abs(np.dot(c - centre, n)) > wall or abs(np.dot(c - centre, u)) > (width + w) / 2 + wall + 4
               for c, w in taken):
            return centre, u
    return None


def connect(rng, layout: Layout, start: list[int], *, door_width, symbol_for, min_piece: float) -> None:
    """Add doors until every space is reachable from ``start`` (breadth-first over shared walls)."""

    n = len(layout.spaces)
    adj = {i: [] for i in range(n)}
    for i in range(n):
        for j in range(i + 1, n):
            pi, pj = layout.spaces[i].polygon, layout.spaces[j].polygon
            if not pi.buffer(1).intersects(pj):
                continue
            pieces = [s for s in shared_pieces(pi, pj) if np.linalg.norm(s[1] - s[0]) >= min_piece]
            if pieces:
                adj[i].append((j, pieces[0]))
                adj[j].append((i, pieces[0]))
    linked = {frozenset(o.spaces) for o in layout.openings if len(o.spaces) == 2}
    reached = _reach(start, linked)
    order = list(rng.permutation(n))
    while len(reached) < n:
        added = False
        for i in order:
            if i in reached:
                continue
            options = [(j, piece) for j, piece in adj[i] if j in reached]
            if not options:
                continue
            j, piece = options[rng.integers(len(options))]
            if add_door(rng, layout, i, j, piece, door_width(i, j), symbol_for(i, j)):
                linked.add(frozenset((i, j)))
                reached = _reach(start, linked)
                added = True
        if not added:
            break


def _reach(start, linked) -> set:
    """Spaces reachable from ``start`` through the door pairs in ``linked``."""
    reached, frontier = set(start), list(start)
    while frontier:
        k = frontier.pop()
        for pair in linked:
            if k in pair:
                (other,) = pair - {k}
                if other not in reached:
                    reached.add(other)
                    frontier.append(other)
    return reached


def add_door(rng, layout: Layout, i: int, j: int, piece, width: float, symbol: str, *, where="any") -> bool:
    taken = [(o.centre, o.width) for o in layout.openings]
    placed = place_on_piece(rng, piece, width, layout.wall, where=where, taken=taken)
    if placed is None:
        return False
    centre, u = placed
    rooms = [k for k in (i, j) if layout.spaces[k].kind == "room"]
    swing_into = rooms[rng.integers(len(rooms))] if rooms else i
    layout.openings.append(Opening("door", centre, u, width, (i, j), symbol, swing_into))
    return True


def add_windows(rng, layout: Layout, *, per_side: int, width_range, skip=()) -> None:
    outline = layout.outline()
    for k, space in enumerate(layout.spaces):
        if space.kind != "room" or k in skip or k in layout.railings:
            continue
        for piece in exterior_pieces(space.polygon, outline)[:2]:
            for _ in range(rng.integers(1, per_side + 1)):
                width = float(rng.integers(*width_range))
                taken = [(o.centre, o.width) for o in layout.openings]
                placed = place_on_piece(rng, piece, width, layout.wall, taken=taken)
                if placed is not None:
                    layout.openings.append(Opening("window", placed[0], placed[1], width, (k,), "window"))


def corridor_blocks(outer: Polygon, corridor) -> list[Polygon]:
    """Rectangles tiling ``outer`` minus ``corridor`` (both axis-aligned), merged into maximal runs."""
    xs = sorted({round(x, 6) for x in _xs(outer) + _xs(corridor)})
    ys = sorted({round(y, 6) for y in _ys(outer) + _ys(corridor)})
    free = np.zeros((len(ys) - 1, len(xs) - 1), bool)
    for r in range(len(ys) - 1):
        for c in range(len(xs) - 1):
            mid = Point((xs[c] + xs[c + 1]) / 2, (ys[r] + ys[r + 1]) / 2)
            free[r, c] = outer.contains(mid) and not corridor.contains(mid)
    runs = []  # (row0, row1, col0, col1) half-open
    for r in range(free.shape[0]):
        c = 0
        while c < free.shape[1]:
            if not free[r, c]:
                c += 1
                continue
            c1 = c
            while c1 < free.shape[1] and free[r, c1]:
                c1 += 1
            runs.append([r, r + 1, c, c1])
            c = c1
    merged = True
    while merged:  # stack runs with the same columns in consecutive rows
        merged = False
        for a in runs:
            for b in runs:
                if a is not b and a[1] == b[0] and a[2:] == b[2:]:
                    a[1] = b[1]
                    runs.remove(b)
                    merged = True
                    break
            if merged:
                break
    return [box(xs[c0], ys[r0], xs[c1], ys[r1]) for r0, r1, c0, c1 in runs]


def _xs(g) -> list:
    return [p[0] for p in _all_coords(g)]


def _ys(g) -> list:
    return [p[1] for p in _all_coords(g)]


def _all_coords(g) -> list:
    out = []
    for poly in getattr(g, "geoms", [g]):
        out += list(poly.exterior.coords)
        for ring in poly.interiors:
            out += list(ring.coords)
    return out


def split_strips(rng, lo: float, hi: float, widths) -> list[float]:
    """Cut positions splitting [lo, hi] into strips whose widths fall in ``widths`` (min, max)."""
    wmin, wmax = widths
    cuts, x = [lo], lo
    while hi - x > wmax:
        step = float(rng.integers(wmin, wmax + 1))
        if hi - (x + step) < wmin:
            step = (hi - x) / 2
        x += step
        cuts.append(round(x))
    cuts.append(hi)
    return cuts
