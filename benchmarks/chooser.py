"""Which segmenter's map to keep for a plan: the data the ``auto`` segmenter's rule was fitted on.

    python benchmarks/chooser.py [--segmenters unet,classical] [--out benchmarks/results/chooser.json]

For plans of *tuning* sets only (varied style seed 5000, hospital/residential presets seed 9600, the
last tenth of R3D's train split, CVC-FP's training families), each segmenter's map (OCR off) is
scored against the truth and described by the features the rule may use (see
``floortopo.pipeline.map_features``). The rule is then chosen on these rows and written into
``floortopo/presets/auto.toml`` by hand, with this file named beside it; test sets never enter.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from floortopo.datasets import CVCFP, R3D
from floortopo.datasets.cvcfp import VALIDATION_FAMILIES, style_family
from floortopo.datasets.truth import truth_map_from_labels
from floortopo.evaluate import score_maps
from floortopo.pipeline import Pipeline, map_features
from floortopo.synth import generate_plan
from floortopo.synth.styles import WALL_FAMILIES

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


def tuning_plans(per_family: int = 3):
    for i, fam in enumerate(WALL_FAMILIES * per_family):
        plan = generate_plan("varied", seed=5000, index=i, family=fam)
        yield f"varied-{fam}", plan.id, plan.image, plan.map, False
    for style in ("hospital", "residential"):
        for i in range(6):
            plan = generate_plan(style, seed=9600, index=i)
            yield style, plan.id, plan.image, plan.map, False
    train = R3D(DATA / "r3d", split="train")
    for k in range(len(train) - 18, len(train)):  # the validation tenth of the training split
        s = train[k]
        yield "r3d-train", s.id, s.image, truth_map_from_labels(s), True
    cvc = CVCFP(DATA / "cvc-fp", split="train")
    cvc.ids = [i for i in cvc.ids if not i.startswith("image")][:10]  # the large scans are slow
    for s in cvc:
        if style_family(s.id) not in VALIDATION_FAMILIES:
            yield "cvc-train", s.id, s.image, s.map, True


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="unet,classical")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "chooser.json"))
    args = ap.parse_args()
    names = args.segmenters.split(",")
    pipes = {n: Pipeline.from_config(segmenter=n, ocr="none") for n in names}
    rows = []
    for kind, pid, image, truth, corridors_as_rooms in tuning_plans():
        row = {"set": kind, "plan": pid}
        for name, pipe in pipes.items():
            result = pipe.run(image)
            pred = result.map
            if corridors_as_rooms:
                for node in pred.nodes:
                    if node["kind"] == "corridor":
                        node["kind"] = "room"
            s = score_maps(pred, truth)
            row[name] = {"rooms_tp": s.rooms.tp, "rooms_fp": s.rooms.fp, "doors_tp": s.doors.tp,
                         "doors_fp": s.doors.fp, "truth_rooms": s.rooms.truth, "truth_doors": s.doors.truth,
                         "features": map_features(result)}
        rows.append(row)
        print(json.dumps(row), flush=True)
    Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
