"""Auto's maps with one candidate list against another, on tuning sets: what its candidates were chosen on.

    python benchmarks/auto_candidates.py cvc-train [--first 12]  # CVC-FP training families, no image0* scans
    python benchmarks/auto_candidates.py r3d-train              # R3D train's last 18 and first 40 plans
    python benchmarks/auto_candidates.py synth                  # varied seed 5000 and presets seed 9600
    python benchmarks/auto_candidates.py cvc-val                # held out: run once, after choosing
    options: --lists 'LABEL;LABEL' (default every list), --graph '{"twin_reach": 0}' (graph options),
             --no-unions (no map of two candidates together; see AutoSegmenter's unions)

Each candidate list (``LISTS``) maps every plan (OCR off); rooms and doors are Table III matches
(on CVC-FP and R3D, which have no corridor truth, corridors count as rooms), rooms by IoU >= 0.5
there, with which candidate each plan's map came from. Prints a markdown table.
"""

from __future__ import annotations

import argparse
import collections
import itertools
import json
import time
from pathlib import Path

from floortopo.datasets import CVCFP
from floortopo.evaluate import RegionScore, TopologyScore, corridors_as_rooms, score_maps, score_regions
from floortopo.pipeline import Pipeline
from floortopo.segment.auto import CANDIDATES, AutoSegmenter

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
LISTS = {"classical, unet": ("classical", "unet"),
         "classical, unet, unet at 1300 px": ("classical", "unet", ("unet", {"map_max_side": 1300})),
         **{f"+ unet at {side} px": ("classical", "unet", ("unet", {"map_max_side": 1300}),
                                     ("unet", {"map_min_side": side})) for side in (900, 1000, 1200)},
         "+ unet with faint ink darkened": ("classical", "unet", ("unet", {"map_max_side": 1300}),
                                            ("unet", {"map_min_side": 1000}), ("unet", {"map_darken_ink": True})),
         "+ unet darkened and bolder (shipped)": CANDIDATES}


def plans(which: str):
    """(truth map, room regions or None, image) of a set's plans; synthetic plans have no regions."""
    if which == "r3d-train":  # the 18 plans of its validation tenth and the first 40
        from floortopo.datasets import R3D
        from floortopo.datasets.truth import truth_map_from_labels

        train = R3D(DATA / "r3d", split="train")
        for k in [*range(40), *range(len(train) - 18, len(train))]:
            s = train[k]
            yield truth_map_from_labels(s), s.rooms, s.image
        return
    if which == "synth":
        import sys

        sys.path.insert(0, str(Path(__file__).parent))
        from chooser import tuning_plans

        for _, _, image, truth, real, _ in tuning_plans():
            if real:
                return
            yield truth, None, image
        return
    for s in cvc_set(which):
        yield s.map, s.rooms, s.image


def cvc_set(which: str) -> CVCFP:
    """The CVC-FP plans of ``cvc-train`` or ``cvc-val`` as tuned and measured here: no image0* scans
    (the 42 MP scans take minutes each)."""
    cvc = CVCFP(DATA / "cvc-fp", split=which.removeprefix("cvc-"))
    cvc.ids = [i for i in cvc.ids if not i.startswith("image")]
    return cvc


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("set", choices=("cvc-train", "cvc-val", "r3d-train", "synth"))
    ap.add_argument("--graph", default="{}", help="graph options as JSON, e.g. '{\"twin_reach\": 0}'")
    ap.add_argument("--first", type=int, help="only the set's first N plans")
    ap.add_argument("--lists", help="the LISTS labels to run, separated by ';' (default all)")
    ap.add_argument("--no-unions", action="store_true", help="no union maps (AutoSegmenter(unions=()))")
    args = ap.parse_args()
    print(f"| {args.set}: candidates | plans | rooms % | doors % | room FP % | door FP % | rooms by IoU R / P | s "
          "| maps kept |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, candidates in LISTS.items():
        if args.lists and label not in args.lists.split(";"):
            continue
        pipe = Pipeline.from_config({"ocr": "none", "graph": json.loads(args.graph)})
        pipe.segmenter = AutoSegmenter(candidates=candidates, unions=() if args.no_unions else None)
        topo, regions, kept, t0, n = TopologyScore(), RegionScore(), collections.Counter(), time.time(), 0
        for truth, rooms, image in itertools.islice(plans(args.set), args.first):
            result = pipe.run(image)
            if rooms is None:
                topo.add(score_maps(result.map, truth))
            else:
                topo.add(score_maps(corridors_as_rooms(result.map), truth))
                regions.add(score_regions(result.rooms, rooms))
            kept[pipe.segmenter.last_choice] += 1
            n += 1
        p = topo.percentages()
        iou = f"{100 * regions.matched / regions.truth:.1f} / {100 * regions.matched / regions.predicted:.1f}" \
            if regions.truth else "-"
        print(f"| {label} | {n} | {p['rooms']:.1f} | {p['doors']:.1f} | {100 * topo.rooms.fp / topo.rooms.truth:.1f} | "
              f"{100 * topo.doors.fp / topo.doors.truth:.1f} | {iou} | {time.time() - t0:.0f} | "
              f"{', '.join(f'{k} {v}' for k, v in kept.items())} |", flush=True)


if __name__ == "__main__":
    main()
