"""Parameter counts beside the paper's, and CPU seconds per training step and per 512x512 inference.

    python benchmarks/networks.py [--threads 2]

Writes benchmarks/results/networks.md: Table II rows (CEFRN ablations), the baselines, training
step time for the cpu recipe (batch 4 x 256 px crops) and the paper recipe (batch 1 x 512 px),
and inference at 512x512 in torch and onnxruntime.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from floortopo.segment.neural import MODELS, count_parameters, create_model
from floortopo.segment.neural.train import RECIPES, prepare_model, train_step

RESULTS = Path(__file__).parent / "results"
ABLATIONS = [("Model-0", 0, 0, 0, 14.88), ("Model-T", 1, 0, 0, 15.14), ("Model-C", 0, 1, 0, 4.00),
             ("Model-M", 0, 0, 1, 15.03), ("Model-TC", 1, 1, 0, 4.25), ("Model-CM", 0, 1, 1, 4.14),
             ("Model-TM", 1, 0, 1, 15.28), ("CEFRN", 1, 1, 1, 4.40)]


def step_seconds(model, batch: int, size: int, repeats: int = 1, bf16: bool = False) -> float:
    """One training step as ``train`` runs it; ``bf16``: the cpu recipe's bfloat16 autocast + channels-last."""
    rec = replace(RECIPES["cpu"], precision="bf16" if bf16 else "fp32")
    model = prepare_model(model, "cpu", rec)
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)
    x = torch.rand(batch, 3, size, size)
    y = torch.randint(0, 3, (batch, size, size))
    times = []
    for _ in range(repeats + 1):
        t0 = time.perf_counter()
        train_step(model, opt, x, y, rec)
        times.append(time.perf_counter() - t0)
    return float(np.median(times[1:]))


def infer_seconds(model) -> tuple[float, float]:
    from floortopo.segment.neural.segmenter import onnx_session

    model.eval()
    x = torch.rand(1, 3, 512, 512)
    with torch.inference_mode():
        model(x)
        t0 = time.perf_counter()
        model(x)
        t_torch = time.perf_counter() - t0
    session = onnx_session(model)
    session.run(None, {"image": x.numpy()})
    t0 = time.perf_counter()
    session.run(None, {"image": x.numpy()})
    return t_torch, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--time", default="cefrn,unetpp,deeplabv3p", help="networks to time (others: counts only)")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    lines = ["# Networks: parameters and CPU speed", "",
             f"`python benchmarks/networks.py --threads {args.threads} --time {args.time}` on the 2-core CPU "
             "machine (one timed step after a warm-up step; '-': not timed).", "",
             "## CEFRN ablations (Table II)", "", "| model | TDDS | MRB | PAM | params (M) | paper (M) | gap |",
             "|---|---|---|---|---|---|---|"]
    from floortopo.segment.neural.cefrn import CEFRN

    for name, t, c, p, paper in ABLATIONS:
        n = count_parameters(CEFRN(tdds=bool(t), mrb=bool(c), pam=bool(p))) / 1e6
        lines.append(f"| {name} | {'✓' if t else ''} | {'✓' if c else ''} | {'✓' if p else ''} | {n:.2f} | {paper:.2f} | "
                     f"{100 * (n - paper) / paper:+.1f} % |")
        print(name, f"{n:.2f}", paper)
    lines += ["", "## All networks", "",
              "| network | params (M) | paper (M) | train s/step 4x256² fp32 | train s/step 4x256² bf16 (cpu recipe) "
              "| train s/step 1x512² fp32 (paper recipe) | infer 512² torch s | infer 512² onnxruntime s |",
              "|---|---|---|---|---|---|---|---|"]
    for name, (_, paper) in MODELS.items():
        model = create_model(name)
        n = count_parameters(model) / 1e6
        if name not in args.time.split(","):
            cells = ["-"] * 5
        else:
            cells = [f"{step_seconds(model, 4, 256):.1f}", f"{step_seconds(create_model(name), 4, 256, bf16=True):.1f}",
                     f"{step_seconds(model, 1, 512):.1f}",
                     *[f"{v:.2f}" for v in infer_seconds(create_model(name))]]
        lines.append(f"| {name} | {n:.2f} | {paper:.2f} | " + " | ".join(cells) + " |")
        print(lines[-1])
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "networks.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
