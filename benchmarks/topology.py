"""Table III on our data: room, door and intersection nodes, names and door adjacency.

    python benchmarks/topology.py [--segmenters classical] [--n 50] [--ocr rapidocr] [--r3d PATH]

Synthetic hospital plans come from test seed 777 (never used for tuning; tuning used seed 5000).
R3D test plans (53) are scored on rooms and doors derived from their labels; R3D has no corridor
truth, so predicted corridors are scored as rooms there. Writes benchmarks/results/topology.md.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from floortopo.datasets import R3D
from floortopo.datasets.truth import truth_map_from_labels
from floortopo.evaluate import TopologyScore, score_maps
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan

RESULTS = Path(__file__).parent / "results"
TEST_SEED = 777
TARGETS = "rooms >= 99 %, doors >= 98 %, intersections >= 95 %, FP <= 2 %, names >= 95 %, adjacency >= 97 %"


def run_synthetic(pipe: Pipeline, n: int, style: str = "hospital") -> tuple[TopologyScore, float]:
    total, t0 = TopologyScore(), time.perf_counter()
    for i in range(n):
        plan = generate_plan(style, seed=TEST_SEED, index=i)
        total.add(score_maps(pipe.run(plan.image).map, plan.map))
    return total, (time.perf_counter() - t0) / n


def run_r3d(pipe: Pipeline, root: Path) -> tuple[TopologyScore, float]:
    total, t0 = TopologyScore(), time.perf_counter()
    ds = R3D(root, split="test")
    for sample in ds:
        pred = pipe.run(sample.image).map
        for node in pred.nodes:
            if node["kind"] == "corridor":
                node["kind"] = "room"
        total.add(score_maps(pred, truth_map_from_labels(sample)))
    return total, (time.perf_counter() - t0) / len(ds)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="classical")
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--ocr", default="rapidocr")
    ap.add_argument("--residential", type=int, default=20, help="residential plans too (0: none)")
    ap.add_argument("--r3d", default=str(Path(__file__).resolve().parents[2] / "shared" / "data" / "r3d"))
    args = ap.parse_args()
    lines = ["# Topology (Table III on our data)", "",
             f"Command: `python benchmarks/topology.py --segmenters {args.segmenters} --n {args.n} --ocr {args.ocr} "
             f"--residential {args.residential}`.",
             f"Synthetic: {args.n} hospital plans, seed {TEST_SEED} (test seed; tuning used seed 5000). "
             f"Targets for `classical` there: {TARGETS}.", ""]
    raw = {}
    for name in args.segmenters.split(","):
        pipe = Pipeline.from_config(segmenter=name, ocr=args.ocr)
        syn, syn_s = run_synthetic(pipe, args.n)
        lines += [f"## `{name}` on synthetic hospital plans ({syn_s:.1f} s/plan)", "", syn.table(), ""]
        print(name, "synthetic\n" + syn.table())
        raw[name] = {"synthetic": syn.as_dict()}
        if args.residential:
            res, res_s = run_synthetic(pipe, args.residential, "residential")
            lines += [f"## `{name}` on synthetic residential plans ({args.residential}, seed {TEST_SEED}, "
                      f"{res_s:.1f} s/plan; no targets set)", "", res.table(), ""]
            print(name, "residential\n" + res.table())
            raw[name]["residential"] = res.as_dict()
        if Path(args.r3d).is_dir():
            r3d, r3d_s = run_r3d(pipe, Path(args.r3d))
            lines += [f"## `{name}` on R3D test (53 plans, {r3d_s:.1f} s/plan; rooms and doors only)", "",
                      r3d.table(), ""]
            print(name, "R3D\n" + r3d.table())
            raw[name]["r3d"] = r3d.as_dict()
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "topology.md").write_text("\n".join(lines) + "\n")
    (RESULTS / "topology.json").write_text(json.dumps(raw, indent=1) + "\n")


if __name__ == "__main__":
    main()
