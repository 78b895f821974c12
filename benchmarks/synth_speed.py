"""Generator speed: N hospital plans (about 1200x900 px) written with W worker processes.

    python benchmarks/synth_speed.py [--n 100] [--workers 2]

Prints the wall time and writes benchmarks/results/synth_speed.md; also renders a few plans
beside their masks into benchmarks/results/synth_examples.png.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from floortopo.classes import colourise
from floortopo.imageio import save_png
from floortopo.synth import generate_plan, write_plans

RESULTS = Path(__file__).parent / "results"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    rows = []
    for style in ("hospital", "residential"):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            write_plans(out, style=style, n=args.n, seed=900, workers=args.workers)
            dt = time.perf_counter() - t0
            sizes = [p.stat().st_size for p in Path(out).glob("*.png")]
        plan = generate_plan(style, seed=900)
        h, w = plan.mask.shape
        rows.append((style, args.n, args.workers, dt, f"{w}x{h}", sum(sizes) / len(sizes) / 1024))
        print(f"{style}: {args.n} plans in {dt:.1f} s with {args.workers} workers ({dt / args.n * 1000:.0f} ms/plan)")
    RESULTS.mkdir(exist_ok=True)
    lines = ["# Synthetic plan generator speed", "",
             f"Machine: {os.cpu_count()} cores. Command: `python benchmarks/synth_speed.py --n {args.n} "
             f"--workers {args.workers}`.", "",
             "| style | plans | workers | seconds | ms / plan | first plan size | mean PNG KiB |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {s} | {n} | {w} | {dt:.1f} | {dt / n * 1000:.0f} | {size} | {kib:.0f} |"
              for s, n, w, dt, size, kib in rows]
    (RESULTS / "synth_speed.md").write_text("\n".join(lines) + "\n")
    _examples()


def _examples() -> None:
    """Three plans of each style (hospital left, residential right), each beside its class mask."""
    import cv2

    columns = []
    for style in ("hospital", "residential"):
        tiles = []
        for index in range(3):
            plan = generate_plan(style, seed=900, index=index)
            pair = np.concatenate([plan.image, colourise(plan.mask)], axis=1)
            size = (1200, int(1200 * pair.shape[0] / pair.shape[1]))
            tiles.append(cv2.resize(pair, size, interpolation=cv2.INTER_AREA))
        columns.append(tiles)
    height = max(t.shape[0] for col in columns for t in col)
    rows = [np.concatenate([np.pad(t, ((0, height - t.shape[0]), (0, 10), (0, 0)), constant_values=255)
                            for t in row], axis=1) for row in zip(*columns)]
    save_png(RESULTS / "synth_examples.png", np.concatenate(rows, axis=0))


if __name__ == "__main__":
    main()
