"""Per-stage time and peak memory of the pipeline on plans from 0.25 to 16 megapixels, or on given plans.

    python benchmarks/stage_timing.py [--sizes 0.25,1,4,16] [--segmenter classical] [--ocr none] [--repeats 5]
    python benchmarks/stage_timing.py --plans A.png,B.png [--segmenter auto] [--ocr rapidocr] [--repeats 1]

Each size runs in a fresh process (so peak RSS is that run's): a synthetic hospital plan is scaled
to the size, segmented, read (``--ocr rapidocr``: the whole-plan pass and the re-read of unnamed
rooms, timed apart) and mapped, ``repeats`` times; each stage's time is its median over the runs (one run varies by a third on a busy machine).
The graph stages' target is <= 100 ms per megapixel on 2 cores, growing linearly.
Writes benchmarks/results/stage_timing.md (every run kept in stage_timing.json; a run replaces its own).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

RESULTS = Path(__file__).parent / "results"
NOTES = "## Notes"  # stage_timing.md's hand-written part, kept when a run rewrites the tables
GRAPH_STAGES = ("denoise", "rooms", "doors", "names", "corridors", "intersections", "edges")

CHILD = r"""
import json, resource, sys, time
import cv2, numpy as np
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan
size, segmenter, repeats, ocr = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
plan = generate_plan("hospital", seed=4242)
h, w = plan.mask.shape
pipe = Pipeline.from_config(segmenter=segmenter, ocr=ocr)
pipe.run(cv2.resize(plan.image, (w // 2, h // 2)))  # imports and first-call costs out of the way
if size.replace(".", "", 1).isdigit():
    scale = (float(size) * 1e6 / (h * w)) ** 0.5
    image, name = cv2.resize(plan.image, (int(w * scale), int(h * scale)), interpolation=cv2.INTER_LINEAR), ""
else:
    image, name = size, size.rsplit("/", 1)[-1]  # a plan's file, loaded by the run (its loading timed with it)
runs = []
for _ in range(repeats):
    t0 = time.perf_counter()
    result = pipe.run(image)
    runs.append({**result.timings, "total": time.perf_counter() - t0})
median = {k: float(np.median([r[k] for r in runs])) for k in runs[0]}
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
shape = result.segmentation.shape
print(json.dumps({"plan": name, "mp": shape[0] * shape[1] / 1e6, "peak_mib": peak, **median,
                  "room_nodes": len(result.map.nodes_of("room"))}))
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="0.25,1,4,16")
    ap.add_argument("--plans", help="comma-separated plan files, each timed at its own size (instead of --sizes)")
    ap.add_argument("--segmenter", default="classical")
    ap.add_argument("--repeats", type=int, default=5, help="runs per size; stage times are their medians")
    ap.add_argument("--ocr", default="none", help="OCR backend (default none: the graph stages' own protocol)")
    args = ap.parse_args()
    rows = []
    for size in (args.plans or args.sizes).split(","):
        out = subprocess.run([sys.executable, "-c", CHILD, size, args.segmenter, str(args.repeats), args.ocr],
                             capture_output=True, text=True)
        if out.returncode != 0:
            raise SystemExit(out.stderr)
        row = json.loads(out.stdout.strip().splitlines()[-1])
        row["graph"] = sum(row[k] for k in GRAPH_STAGES)
        rows.append(row)
        print(f"{row['plan']} {row['mp']:.2f} MP: segment {row['segment']:.2f} s, graph {row['graph']:.2f} s "
              f"({row['graph'] / row['mp'] * 1000:.0f} ms/MP), total {row['total']:.1f} s, "
              f"peak {row['peak_mib']:.0f} MiB", flush=True)
    key = f"{args.segmenter} / OCR {args.ocr}" + (" / real plans" if args.plans else "")
    what = f"--plans {args.plans}" if args.plans else f"--sizes {args.sizes}"
    store = RESULTS / "stage_timing.json"
    runs = json.loads(store.read_text()) if store.is_file() else {}
    runs[key] = {"command": f"python benchmarks/stage_timing.py {what} --segmenter {args.segmenter} "
                            f"--ocr {args.ocr} --repeats {args.repeats}", "repeats": args.repeats, "rows": rows}
    RESULTS.mkdir(exist_ok=True)
    store.write_text(json.dumps(runs, indent=1) + "\n")
    page = RESULTS / "stage_timing.md"
    notes = page.read_text().partition(NOTES)[2] if page.is_file() else ""
    page.write_text(render(runs) + (f"\n{NOTES}{notes}" if notes else ""))


def render(runs: dict) -> str:
    lines = ["# Per-stage time and peak memory", "",
             "One fresh process per size, 2-core machine. Times in ms, each the median of the runs' repeats; "
             "graph = sum of the graph stages (target <= 100 ms per MP); total = the whole `Pipeline.run`, "
             "image loading included. A run per segmenter and OCR backend; a run replaces its own section."]
    for key, run in runs.items():
        lines += ["", f"## {key}", "", f"`{run['command']}`", "",
                  "| MP | segment | ocr | ocr re-read | " + " | ".join(GRAPH_STAGES) +
                  " | graph | graph ms/MP | total | peak RSS MiB | room nodes |",
                  "|---" * (len(GRAPH_STAGES) + 9) + "|"]
        for r in run["rows"]:
            stages = " | ".join(f"{r[k] * 1000:.0f}" for k in GRAPH_STAGES)
            size = f"{r['plan']} {r['mp']:.2f}" if r.get("plan") else f"{r['mp']:.2f}"
            lines.append(f"| {size} | {r['segment'] * 1000:.0f} | {r.get('ocr', 0) * 1000:.0f} | "
                         f"{r.get('ocr_reread', 0) * 1000:.0f} | {stages} | {r['graph'] * 1000:.0f} | "
                         f"{r['graph'] / r['mp'] * 1000:.0f} | {r.get('total', 0) * 1000:.0f} | {r['peak_mib']:.0f} | "
                         f"{r['room_nodes']} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
