"""What a map says about its own plausibility, with no truth: the features ``auto`` chooses maps by,
and the warnings a map carries where it has probably collapsed.

A map that misses a plan's walls is not empty, it is wrong: one space over the whole floor, or a
space or two where there are ten rooms. It would route a person through walls without a word, so
such a map says so (``map.meta["warnings"]``; ``floortopo map`` prints them). The two collapse
rules were chosen on the maps of tuning plans (``benchmarks/map_warnings.py --tuning``: auto's and
classical's of R3D train's 58, the synthetic 36 and CVC-FP's first 12 training plans): they flag 38
of the 50 maps there that find under half the rooms, none of the 38 that find half to 80 %, and 1 of
the 124 that find more (a flat whose open living space is 81 % of its floor). Held out (R3D test,
CVC-FP validation, synthetic test seed 777; auto's, classical's and cefrn's maps): 54 of 73, 1 of 45
and 2 of 161 (``benchmarks/results/map_warnings.md``).
"""

from __future__ import annotations

import numpy as np

#: the codes of the warnings that say the map itself has probably collapsed (the rest are facts about it)
COLLAPSE = ("few_spaces", "lumped")
#: at most this many spaces: the plan's walls were probably not read (every map of a tuning plan
#: with two spaces or fewer found under half its rooms)
FEW_SPACES = 2
#: one space holding at least this share of the enclosed floor: walls between rooms were missed
LUMPED_SHARE = 0.8
#: spaces that doors join to at most this many others, apart from the rest of the map, are cut off;
#: a larger set apart is a part of its own (another floor drawn on the same sheet)
CUT_OFF = 2
#: an unreachable-spaces warning names at most this many of them
NAMED = 5


def collapse_warnings(fmap) -> list[dict]:
    """The warnings of a map (its ``meta``) that say the map itself has probably collapsed (:data:`COLLAPSE`):
    whatever is made from it, a route or an export, is in doubt."""
    return [w for w in fmap.meta.get("warnings", []) if w["code"] in COLLAPSE]


def joined_spaces(fmap) -> int:
    """How many spaces the largest set joined by doors holds: the part of the map one can walk around."""
    return max((len(c) for c in _walkable_sets(fmap)), default=0)


def _walkable_sets(fmap) -> list:
    """The sets of spaces (ids) that doors join, largest first."""
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(n["id"] for n in fmap.nodes if n["kind"] in ("room", "corridor"))
    for d in fmap.nodes_of("door"):
        if len(d.get("rooms", ())) == 2:
            g.add_edge(*d["rooms"])
    return sorted(nx.connected_components(g), key=len, reverse=True)


def map_features(built) -> dict:
    """For a :class:`~floortopo.graph.topology.Topology` or a pipeline result: how many spaces its
    map has, how many of them one can walk between (the largest set joined by doors), how many
    doors, how much of the plan is enclosed space, and how much of that space its largest space
    holds (a segmenter that misses walls lumps rooms into one)."""
    fmap, labels = built.map, built.rooms
    return {"spaces": len(fmap.nodes_of("room")) + len(fmap.nodes_of("corridor")), "joined": joined_spaces(fmap),
            "doors": len(fmap.nodes_of("door")), "openings": len(fmap.nodes_of("opening")),
            "enclosed": round(float((labels > 0).mean()), 4), "largest": _largest_share(labels)}


def _largest_share(labels: np.ndarray) -> float:
    """The share of the labelled pixels that the largest label holds (0 with none)."""
    areas = np.bincount(labels.ravel())[1:]
    return round(float(areas.max() / areas.sum()), 4) if areas.sum() else 0.0


def map_warnings(built) -> list[dict]:
    """``[{"code", "message"}]`` for a :class:`~floortopo.graph.topology.Topology` or a pipeline
    result: ``few_spaces`` and ``lumped`` where the map has probably collapsed (see the module's
    note), ``unreachable`` where spaces have no door to the rest of the map, alone or with at most
    :data:`CUT_OFF` others (no route reaches them)."""
    sets = _walkable_sets(built.map)  # every room and corridor is in one
    spaces = sum(map(len, sets))
    out = []
    if spaces <= FEW_SPACES:
        out.append({"code": "few_spaces", "message": f"{_too_few(spaces)}; try another segmenter (--segmenter)"})
    elif (largest := _largest_share(built.rooms)) >= LUMPED_SHARE:
        out.append({"code": "lumped", "message": f"one space holds {largest:.0%} of the floor: walls between "
                                                 "rooms were probably missed, so rooms run together; try another "
                                                 "segmenter (--segmenter)"})
    cut = [s for group in sets[1:] if len(group) <= CUT_OFF + 1 for s in sorted(group)]
    if cut and spaces > FEW_SPACES:
        names = [built.map.node(s).get("name") or s for s in cut[:NAMED]]
        more = f" and {len(cut) - NAMED} more" if len(cut) > NAMED else ""
        out.append({"code": "unreachable", "message": f"{len(cut)} of {spaces} spaces have no door to the "
                                                      f"rest of the map, so no route reaches them: "
                                                      f"{', '.join(names)}{more}"})
    return out


def _too_few(spaces: int) -> str:
    if not spaces:
        return "no room or corridor was found: the plan's walls were not read (or the image is no floor plan)"
    found = f"only {spaces} space{'s were' if spaces > 1 else ' was'} found"
    return f"{found}: if the plan has more rooms, its walls were not read"
