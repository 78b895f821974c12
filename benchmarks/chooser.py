"""Which segmenter's map to keep for a plan: the data the ``auto`` segmenter's rule was fitted on.

    python benchmarks/chooser.py [--segmenters unet,classical] [--out benchmarks/results/chooser.json]
    python benchmarks/chooser.py --rules-only     # score the candidate rules on rows already written
    python benchmarks/chooser.py --auto [--rules-only]  # every auto candidate and union: excess_weight

For plans of *tuning* sets only (varied style seed 5000, hospital/residential presets seed 9600, the
last tenth of R3D's train split, CVC-FP's training families), each segmenter's map (OCR off) is
scored against the truth and described by the features the rule may use (see
``floortopo.graph.plausibility.map_features``). Candidate rules are then scored on these rows
(``benchmarks/results/chooser.md``) and the best one set as ``AutoSegmenter``'s defaults by hand;
test sets never enter.
"""

from __future__ import annotations

import argparse
import collections
import json
from pathlib import Path

import cv2
import numpy as np

from floortopo.classes import to_paper_classes
from floortopo.datasets import CVCFP, R3D
from floortopo.datasets.cvcfp import VALIDATION_FAMILIES, style_family
from floortopo.datasets.truth import truth_map_from_labels
from floortopo.evaluate import corridors_as_rooms, score_maps
from floortopo.graph.plausibility import map_features
from floortopo.graph.topology import build_map
from floortopo.metrics import confusion, scores
from floortopo.pipeline import Pipeline
from floortopo.segment import create_segmenter
from floortopo.segment.auto import UNIONS, kept_candidate, union_classes
from floortopo.synth import generate_plan
from floortopo.synth.styles import WALL_FAMILIES

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
RESULTS = Path(__file__).parent / "results"


def tuning_plans(per_family: int = 3):
    for i, fam in enumerate(WALL_FAMILIES * per_family):
        plan = generate_plan("varied", seed=5000, index=i, family=fam)
        yield f"varied-{fam}", plan.id, plan.image, plan.map, False, plan.mask
    for style in ("hospital", "residential"):
        for i in range(6):
            plan = generate_plan(style, seed=9600, index=i)
            yield style, plan.id, plan.image, plan.map, False, plan.mask
    train = R3D(DATA / "r3d", split="train")
    for k in range(len(train) - 18, len(train)):  # the validation tenth of the training split
        s = train[k]
        yield "r3d-train", s.id, s.image, truth_map_from_labels(s), True, s.mask
    cvc = CVCFP(DATA / "cvc-fp", split="train")
    cvc.ids = [i for i in cvc.ids if not i.startswith("image")][:10]  # the large scans are slow
    for s in cvc:
        if style_family(s.id) not in VALIDATION_FAMILIES:
            yield "cvc-train", s.id, s.image, s.map, True, s.mask


def rule_pick(row: dict, order: tuple, isolated_weight: float, lumped_weight: float, margin: float) -> str:
    """The candidate ``AutoSegmenter(candidates=order, isolated_weight=, lumped_weight=, margin=,
    excess_weight=0)`` keeps for a row (these rules came before the door excess weight; see --auto)."""
    return order[kept_candidate([row[name]["features"] for name in order], isolated_weight=isolated_weight,
                                lumped_weight=lumped_weight, excess_weight=0.0, margin=margin)]


def _rules_markdown(head: str, sets: list, rules: dict, cell) -> str:
    """A markdown table: a row per rule, a column per set (``cell(rule, set)``) and their mean."""
    lines = [f"| {head} | " + " | ".join(sets) + " | mean |", "|---" * (len(sets) + 2) + "|"]
    for label, rule in rules.items():
        vals = [cell(rule, s) for s in sets]
        lines.append(f"| {label} | " + " | ".join(f"{v:.1f}" for v in vals) + f" | {sum(vals) / len(vals):.1f} |")
    return "\n".join(lines)


def rules_table(rows: list, names: list) -> str:
    """Per tuning set, (room TP - FP) / truth and (door TP - FP) / truth averaged, in %, for each
    segmenter alone and each candidate rule."""
    rules = {n: (lambda r, n=n: n) for n in names}
    for order in (tuple(names), tuple(reversed(names))):
        for w in (0.0, 0.5, 1.0):
            for lw in (0.0, 0.5, 1.0, 2.0):
                for m in (0.0, 0.1):
                    rules[f"{'>'.join(order)} w{w} l{lw} m{m}"] = \
                        lambda r, o=order, w=w, lw=lw, m=m: rule_pick(r, o, w, lw, m)

    def cell(rule, s):
        t = collections.Counter()
        for r in rows:
            if r["set"] == s:
                t.update({k: v for k, v in r[rule(r)].items() if k != "features"})
        return (50 * (t["rooms_tp"] - t["rooms_fp"]) / t["truth_rooms"]
                + 50 * (t["doors_tp"] - t["doors_fp"]) / t["truth_doors"])

    return _rules_markdown("rule", sorted({r["set"] for r in rows}), rules, cell)


def pixel_rules_table(rows: list, names: list, protocol: str) -> str:
    """Per tuning set, the mean of wall and opening IoU (pooled over the set's plans), in %, for each
    segmenter alone and for each rule deciding whose pixels ``segment`` returns."""
    rules = {n: (lambda r, n=n: n) for n in names}
    for order in (tuple(names), tuple(reversed(names))):
        for m in (0.0, 0.1, 0.25, 0.5, 1.0):
            rules[f"{'>'.join(order)} w0.5 l1.0 m{m}"] = lambda r, o=order, m=m: rule_pick(r[protocol], o, 0.5, 1.0, m)

    def cell(rule, s):
        iou = scores(sum(np.asarray(r[protocol][rule(r)]["confusion"]) for r in rows if r["set"] == s))["iou"]
        return 50 * (iou[1] + iou[2])

    return _rules_markdown(f"rule ({protocol})", sorted({r["set"] for r in rows}), rules, cell)


def map_rows(names: list) -> list:
    """Per tuning plan: each segmenter's map (no OCR) scored against the truth, and its features
    (what auto chooses by)."""
    pipes = {n: Pipeline.from_config(segmenter=n, ocr="none") for n in names}
    rows = []
    for kind, pid, image, truth, rooms_only, _ in tuning_plans():
        row = {"set": kind, "plan": pid}
        for name, pipe in pipes.items():
            result = pipe.run(image)
            pred = corridors_as_rooms(result.map) if rooms_only else result.map
            s = score_maps(pred, truth)
            row[name] = {"rooms_tp": s.rooms.tp, "rooms_fp": s.rooms.fp, "doors_tp": s.doors.tp,
                         "doors_fp": s.doors.fp, "truth_rooms": s.rooms.truth, "truth_doors": s.doors.truth,
                         "features": map_features(result)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def pixel_rows(names: list) -> list:
    """Per tuning plan, at the 512 protocol and at native size: each segmenter's pixel confusion
    against the truth, and the features of the map it gives that same image (what auto chooses by)."""
    segs = {n: create_segmenter(n) for n in names}
    rows = []
    for kind, pid, image, _, _, mask in tuning_plans():
        truth = to_paper_classes(mask)
        small = cv2.resize(image, (512, 512), interpolation=cv2.INTER_AREA)
        row = {"set": kind, "plan": pid}
        for protocol, img, tru in (("512", small, cv2.resize(truth, (512, 512), interpolation=cv2.INTER_NEAREST)),
                                   ("native", image, truth)):
            row[protocol] = {n: {"confusion": confusion(to_paper_classes(seg.segment(img)), tru).tolist(),
                                 "features": map_features(build_map(seg.map_classes(img)))} for n, seg in segs.items()}
        rows.append(row)
        ious = {p: {n: [round(float(v), 3) for v in scores(np.asarray(row[p][n]["confusion"]))["iou"][1:]]
                    for n in names} for p in ("512", "native")}
        print(json.dumps({"plan": pid, **ious}), flush=True)
    return rows


def write_rules(rows: list, names: list) -> None:
    text = ("# Which map auto keeps: candidate rules on the tuning rows\n\n"
            "Rows: `benchmarks/results/chooser.json` (tuning sets only). A rule `a>b wW lL mM` is "
            "`AutoSegmenter(candidates=(a, b), isolated_weight=W, lumped_weight=L, margin=M)`. Cells: the mean of "
            "(room TP - FP) / truth and (door TP - FP) / truth, %. Tuned on all of these; nothing here is held out.\n\n"
            + rules_table(rows, names) + "\n")
    (RESULTS / "chooser.md").write_text(text)
    print(text)


def write_pixel_rules(args, names: list) -> None:
    out = RESULTS / "chooser_pixels.json"
    if args.rules_only:
        rows = json.loads(out.read_text())
    else:
        rows = pixel_rows(names)
        out.write_text(json.dumps(rows) + "\n")
    text = ("# Whose pixels auto's `segment` returns: candidate rules on the tuning rows\n\n"
            "Rows: `benchmarks/results/chooser_pixels.json` (`python benchmarks/chooser.py --pixels`; the tuning "
            "plans of `chooser.md`). A rule `a>b wW lL mM` keeps the pixels of the candidate "
            "`AutoSegmenter(candidates=(a, b), isolated_weight=W, lumped_weight=L, margin=M)` would keep for the "
            "map of the same image. Cells: the mean of wall and opening IoU, pooled over the set's plans, %. "
            "Tuned on all of these; nothing here is held out.\n\n"
            + pixel_rules_table(rows, names, "512") + "\n\n" + pixel_rules_table(rows, names, "native") + "\n")
    (RESULTS / "chooser_pixels.md").write_text(text)
    print(text)


def auto_tuning_plans():
    """The plans auto's door excess weight was chosen on: varied seeds 5000 and 6000 (3 a wall
    family), presets seed 9600 (4 each), every fourth R3D train plan, every fourth plan of CVC-FP's
    training families."""
    for seed in (5000, 6000):
        for i, fam in enumerate(WALL_FAMILIES * 3):
            plan = generate_plan("varied", seed=seed, index=i, family=fam)
            yield f"varied-{fam}", f"{seed}-{i}", plan.image, plan.map, False
    for style in ("hospital", "residential"):
        for i in range(4):
            plan = generate_plan(style, seed=9600, index=i)
            yield style, f"{style}-{i}", plan.image, plan.map, False
    train = R3D(DATA / "r3d", split="train")
    for k in range(0, len(train), 4):
        s = train[k]
        yield "r3d-train", str(k), s.image, truth_map_from_labels(s), True
    cvc = CVCFP(DATA / "cvc-fp", split="train")
    for pid in [i for i in cvc.ids if style_family(i) not in VALIDATION_FAMILIES][1::4]:
        s = cvc[cvc.ids.index(pid)]
        yield "cvc-train", pid, s.image, s.map, True


def auto_rows() -> list:
    """Per plan of :func:`auto_tuning_plans`: the map of each of auto's candidates and unions (no OCR;
    candidates that make the same class map share it), scored and described as in :func:`map_rows`."""
    from floortopo.imageio import light_paper

    built = create_segmenter("auto")._built()
    rows = []
    for kind, pid, image, truth, rooms_only in auto_tuning_plans():
        rgb, made, classes = light_paper(image), {}, {}
        for name, seg in built:
            key = seg.map_key(rgb)
            key = name if key is None else key
            if key not in made:
                made[key] = seg._checked(rgb, seg._map_segment)
            classes[name] = made[key]
        for a, b in UNIONS:
            classes[f"{a} + {b}"] = union_classes(classes[a], classes[b])
        row, seen = {"set": kind, "plan": pid, "cands": {}}, {}
        for name, c in classes.items():
            if id(c) not in seen:
                topo = build_map(c)
                s = score_maps(corridors_as_rooms(topo.map) if rooms_only else topo.map, truth)
                seen[id(c)] = {"rooms_tp": s.rooms.tp, "rooms_fp": s.rooms.fp, "truth_rooms": s.rooms.truth,
                               "doors_tp": s.doors.tp, "doors_fp": s.doors.fp, "truth_doors": s.doors.truth,
                               "features": map_features(topo)}
            row["cands"][name] = seen[id(c)]
        rows.append(row)
        print(kind, pid, flush=True)
    return rows


def auto_pick(cands: dict, auto, names: list, excess_weight: float) -> str:
    """The map ``AutoSegmenter(excess_weight=)`` keeps among a row's candidates (``names``, in auto's
    order) and unions, its other weights those of ``auto``."""
    weights = dict(isolated_weight=auto.isolated_weight, lumped_weight=auto.lumped_weight, excess_weight=excess_weight)
    kept = names[kept_candidate([cands[n]["features"] for n in names], **weights, margin=auto.margin)]
    for a, b in UNIONS:  # as AutoSegmenter._choose: each union must beat the map kept so far
        union = f"{a} + {b}"
        if kept_candidate([cands[kept]["features"], cands[union]["features"]], **weights, margin=auto.union_margin):
            kept = union
    return kept


def write_auto_rules(rows: list) -> None:
    """Counts per set group for each excess weight: rooms and doors found, and false, of the truth."""
    groups = lambda s: s if s in ("r3d-train", "cvc-train") else "synthetic"  # noqa: E731
    lines = ["| excess_weight | " + " | ".join(f"{g} rooms (FP) | {g} doors (FP)" for g in ("synthetic", "r3d-train",
                                                                                           "cvc-train")) + " |",
             "|---" * 7 + "|"]
    auto = create_segmenter("auto")
    names = [name for name, _ in auto._built()]
    for w in (0.0, 0.5, 0.75, 1.0, 1.5):
        t = collections.defaultdict(collections.Counter)
        for r in rows:
            kept = r["cands"][auto_pick(r["cands"], auto, names, w)]
            t[groups(r["set"])].update({k: v for k, v in kept.items() if k != "features"})
        cells = [f"{c['rooms_tp']}/{c['truth_rooms']} ({c['rooms_fp']}) | {c['doors_tp']}/{c['truth_doors']} ({c['doors_fp']})"
                 for c in (t[g] for g in ("synthetic", "r3d-train", "cvc-train"))]
        lines.append(f"| {w} | " + " | ".join(cells) + " |")
    text = ("# Auto's door excess weight on the tuning rows\n\n"
            "Rows: `benchmarks/results/chooser_auto.json` (`python benchmarks/chooser.py --auto`: every candidate's and "
            "union's map of each plan of `auto_tuning_plans`, OCR off). A map's score loses `excess_weight` for "
            "each door beyond one per space (`kept_candidate`); the other weights are the shipped ones. Cells: "
            "found / truth (false). Tuned on all of these; nothing here is held out.\n\n" + "\n".join(lines) + "\n")
    (RESULTS / "chooser_auto.md").write_text(text)
    print(text)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="unet,classical")
    ap.add_argument("--out", default=str(RESULTS / "chooser.json"))
    ap.add_argument("--rules-only", action="store_true", help="score the rules on the rows in --out")
    ap.add_argument("--pixels", action="store_true",
                    help="whose pixels segment() returns: rows to chooser_pixels.json, rules to chooser_pixels.md")
    ap.add_argument("--auto", action="store_true",
                    help="every auto candidate: rows to chooser_auto.json, its excess weights to chooser_auto.md")
    args = ap.parse_args()
    if args.auto:
        out = RESULTS / "chooser_auto.json"
        rows = json.loads(out.read_text()) if args.rules_only else auto_rows()
        if not args.rules_only:
            out.write_text(json.dumps(rows) + "\n")
        write_auto_rules(rows)
        return
    if args.pixels:
        write_pixel_rules(args, args.segmenters.split(","))
        return
    if args.rules_only:
        write_rules(json.loads(Path(args.out).read_text()), args.segmenters.split(","))
        return
    names = args.segmenters.split(",")
    rows = map_rows(names)
    Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")
    write_rules(rows, names)


if __name__ == "__main__":
    main()
