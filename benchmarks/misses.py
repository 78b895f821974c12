"""How maps go wrong on labelled real plans: why truth rooms are missed, and where false doors lie.

    python benchmarks/misses.py [--sets r3d-train,cvc-train] [--first 12] [--segmenter auto]

Each plan is mapped (OCR off) and its spaces (rooms and corridors) are laid on the truth room
labels. A truth room the map misses (no space with IoU >= 0.5) is
- ``merged``: the space over most of it lies mostly outside it (a wall or door to a neighbour was lost),
- ``split``: the space over most of it lies mostly inside it (the room came out in pieces),
- ``missing``: no space covers 30 % of it.
A map's door that matches no truth door (Table III's matching) lies
- ``in one room``: both its spaces lie mostly in one truth room (a room split at a door, or rooms
  the labels merge),
- ``outside``: one of its spaces lies mostly outside the truth rooms,
- ``between rooms``: its spaces lie in two truth rooms with no truth door near it,
- ``one space``: it joins a single space (to the outside).
Truth doors found: the truth doors a map's door matches. CVC-FP sets get a row per drawing-style
family as well (``style_family``), since one family can hold most of a set's misses.
Sets: tuning sets of ``auto_candidates.py`` (``r3d-train``: R3D train's last 18 and first 40 plans;
``cvc-train``: its first ``--first`` training-family plans); ``r3d`` (R3D test) and ``cvc-val``
are held out: run them to measure, not to choose rules by. Writes benchmarks/results/misses.md
(a section per set, replaced when the set runs again).
"""

from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

import cv2
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from floortopo.datasets.cvcfp import style_family  # noqa: E402
from floortopo.evaluate import corridors_as_rooms, match_nodes, region_overlaps  # noqa: E402
from floortopo.pipeline import Pipeline  # noqa: E402
from map_warnings import _sections  # noqa: E402

ROOM_KINDS = ("found", "merged", "split", "missing")
DOOR_KINDS = ("true", "in one room", "outside", "between rooms", "one space")
HELD_OUT = ("r3d", "cvc-val")


def plans(name: str, first: int):
    """(truth map, truth room labels, image, drawing-style family) of one set's plans; the family is
    CVC-FP's (``style_family``), "" for the other sets."""
    import topology
    from auto_candidates import cvc_set
    from auto_candidates import plans as tuning_plans

    if name.startswith("cvc-"):
        cvc = cvc_set(name)
        if name == "cvc-train":
            cvc.ids = cvc.ids[:first]
        for plan_id, sample in zip(cvc.ids, cvc):
            yield sample.map, sample.rooms, sample.image, style_family(plan_id)
        return
    if name in HELD_OUT:
        for image, truth, _, labels in topology.plans(name, 0, topology.DATA):
            yield truth, labels, image, ""
        return
    for plan in tuning_plans(name):
        yield (*plan, "")


def room_kinds(pred: np.ndarray, truth: np.ndarray, min_area: int = 50) -> collections.Counter:
    """How each truth room of ``truth`` fares in the map's region labels ``pred``."""
    p_area = np.bincount(pred.ravel())
    t_area = np.bincount(truth.ravel())
    best = {}  # truth room -> (overlap, space) of the space that covers most of it
    for p, t, n in zip(*region_overlaps(pred, truth)):
        if n > best.get(t, (0, 0))[0]:
            best[t] = (int(n), int(p))
    kinds = collections.Counter()
    for t in np.flatnonzero(t_area >= min_area):
        if t == 0:
            continue
        n, p = best.get(t, (0, 0))
        if n < 0.3 * t_area[t]:
            kinds["missing"] += 1
        elif n / (p_area[p] + t_area[t] - n) >= 0.5:
            kinds["found"] += 1
        else:
            kinds["merged" if n < 0.5 * p_area[p] else "split"] += 1
    return kinds


def truth_room_of(node: dict, truth: np.ndarray) -> int:
    """The truth room label under most of a space's polygon (0: mostly outside every room)."""
    mask = np.zeros(truth.shape, np.uint8)
    cv2.fillPoly(mask, [np.round(np.asarray(node["polygon"], float)).astype(np.int32)], 1)
    under = truth[mask > 0]
    if under.size == 0:
        return 0
    labels, counts = np.unique(under, return_counts=True)
    return int(labels[counts.argmax()]) if counts.max() >= 0.5 * under.size else 0


def door_kinds(pred, truth_map, truth: np.ndarray) -> collections.Counter:
    """How each of the map's doors fares against the truth doors and the truth rooms."""
    matched = match_nodes(pred, truth_map)
    kinds = collections.Counter()
    for door in pred.nodes_of("door"):
        if door["id"] in matched:
            kinds["true"] += 1
            continue
        rooms = [truth_room_of(pred.node(r), truth) for r in door["rooms"]]
        if len(rooms) < 2:
            kinds["one space"] += 1
        elif 0 in rooms:
            kinds["outside"] += 1
        else:
            kinds["in one room" if rooms[0] == rooms[1] else "between rooms"] += 1
    return kinds


def run(name: str, first: int, segmenter: str) -> dict:
    """{family: (room kinds, door kinds, plans, truth doors)} of one set ("" holds the whole set)."""
    pipe = Pipeline.from_config(segmenter=segmenter, ocr="none")
    tallies = collections.defaultdict(lambda: [collections.Counter(), collections.Counter(), 0, 0])
    for truth_map, labels, image, family in plans(name, first):
        result = pipe.run(image)
        rooms = room_kinds(result.rooms, labels)
        doors = door_kinds(corridors_as_rooms(result.map), truth_map, labels)
        for key in {"", family}:
            tally = tallies[key]
            tally[0] += rooms
            tally[1] += doors
            tally[2] += 1
            tally[3] += len(truth_map.nodes_of("door"))
    return dict(tallies)


def section(name: str, segmenter: str, first: int, tallies: dict) -> str:
    role = "held out" if name in HELD_OUT else "tuning set"
    rooms, doors, count, truth_doors = tallies[""]
    n_rooms, n_doors = sum(rooms.values()), sum(doors.values())
    lines = [f"## {name} ({role}), {segmenter}", "",
             f"`python benchmarks/misses.py --sets {name} --segmenter {segmenter}"
             + (f" --first {first}" if name == "cvc-train" else "") + f"`: {count} plans.", "",
             "| truth rooms | " + " | ".join(ROOM_KINDS) + " |", "|---" * (len(ROOM_KINDS) + 1) + "|",
             f"| {n_rooms} | " + " | ".join(_cell(rooms[k], n_rooms) for k in ROOM_KINDS) + " |", "",
             "| map doors | " + " | ".join(DOOR_KINDS) + " | truth doors found |", "|---" * (len(DOOR_KINDS) + 2) + "|",
             f"| {n_doors} | " + " | ".join(_cell(doors[k], n_doors) for k in DOOR_KINDS)
             + f" | {_cell(doors['true'], truth_doors)} of {truth_doors} |"]
    families = sorted(k for k in tallies if k)
    if families:
        lines += ["", "By drawing-style family:", "",
                  "| family | plans | truth rooms | found | merged | split | missing | truth doors | found | false doors |",
                  "|---" * 10 + "|"]
        for family in families:
            rooms, doors, count, truth_doors = tallies[family]
            n = sum(rooms.values())
            lines.append(f"| {family} | {count} | {n} | " + " | ".join(_cell(rooms[k], n) for k in ROOM_KINDS)
                         + f" | {truth_doors} | {_cell(doors['true'], truth_doors)} | "
                         f"{sum(doors.values()) - doors['true']} |")
    return "\n".join(lines) + "\n"


def _cell(n: int, total: int) -> str:
    return f"{n} ({100 * n / total:.1f} %)" if total else "0"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sets", default="r3d-train,cvc-train")
    ap.add_argument("--first", type=int, default=12, help="cvc-train: its first N plans (61 is all but image0*)")
    ap.add_argument("--segmenter", default="auto")
    args = ap.parse_args()
    out = HERE / "results" / "misses.md"
    sections = _sections(out.read_text()) if out.is_file() else {}
    for name in args.sets.split(","):
        text = section(name, args.segmenter, args.first, run(name, args.first, args.segmenter))
        sections[text.split("\n", 1)[0]] = text
        print(text, flush=True)
        out.write_text(INTRO + "\n" + "\n".join(sections.values()))


INTRO = __doc__.split("\n\n", 2)[2].replace("Writes benchmarks/results/misses.md\n(a section per set, replaced when "
                                             "the set runs again).", "")
INTRO = "# How maps miss: rooms missed and false doors, by kind\n\n" + INTRO.strip() + "\n"


if __name__ == "__main__":
    main()
