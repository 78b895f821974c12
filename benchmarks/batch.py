"""Batch mapping throughput: plans per second for 1 and 2 local workers and the dask engine.

    python benchmarks/batch.py [--n 40] [--segmenter classical] [--ocr none]

Maps the same ``--n`` synthetic hospital plans (seed 4500) with each engine into fresh folders,
checks the maps are byte-identical across engines, then maps again to time the resumed run (all
skipped). Peak memory: the largest resident set any worker reached. Results: benchmarks/results/batch.md.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from floortopo.batch import map_plans
from floortopo.synth import write_plans

RESULTS = Path(__file__).parent / "results"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--segmenter", default="classical")
    ap.add_argument("--ocr", default="none")
    args = ap.parse_args()
    overrides = {"segmenter": args.segmenter, "ocr": args.ocr}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_plans(tmp / "plans", style="hospital", n=args.n, seed=4500, workers=2)
        for p in (tmp / "plans").glob("*_mask.png"):
            p.unlink()
        rows, outputs = [], {}
        for label, engine, workers in (("local, 1 worker", "local", 1), ("local, 2 workers", "local", 2),
                                       ("dask LocalCluster, 2 workers", "dask", 2)):
            out = tmp / f"out-{engine}-{workers}"
            t0 = time.perf_counter()
            done = map_plans([str(tmp / "plans" / "*.png")], out, overrides=overrides, workers=workers,
                             engine=engine, progress=False)
            seconds = time.perf_counter() - t0
            t0 = time.perf_counter()
            again = map_plans([str(tmp / "plans" / "*.png")], out, overrides=overrides, workers=workers,
                              engine=engine, progress=False)
            resumed = time.perf_counter() - t0
            assert all(r["status"] == "skipped" for r in again)
            outputs[label] = {p.name: p.read_bytes() for p in out.glob("*.json")}
            rows.append((label, len(done), seconds, max(r["peak_mib"] for r in done), resumed))
            print(rows[-1], flush=True)
        first = next(iter(outputs.values()))
        identical = all(o == first for o in outputs.values())
    lines = ["# Batch mapping", "", f"Command: `python benchmarks/batch.py --n {args.n} --segmenter {args.segmenter} "
             f"--ocr {args.ocr}`; {args.n} synthetic hospital plans (seed 4500, about 1 MP each), 2-core machine. "
             f"Maps byte-identical across engines: **{'yes' if identical else 'NO'}**.", "",
             "| engine | plans | seconds | plans/s | peak RSS per worker, MiB | resumed run, s (all skipped) |",
             "|---|---|---|---|---|---|"]
    for label, n, seconds, peak, resumed in rows:
        lines.append(f"| {label} | {n} | {seconds:.1f} | {n / seconds:.2f} | {peak:.0f} | {resumed:.2f} |")
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "batch.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
