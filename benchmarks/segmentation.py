"""Table I on the R3D test split (53 plans): per-class IoU / precision / recall / F-beta (beta^2 = 0.3),
mIoU and mF-beta, at the DFPR/paper 512x512 protocol and at native resolution, with parameters,
the mean time per native plan (default runtime) and CPU inference time on one 512x512 plan for torch
and onnxruntime side by side.

    python benchmarks/segmentation.py [--segmenters classical,cefrn] [--weights cefrn=runs/cefrn,...]

Networks without trained weights are skipped with a note. Rows are kept per segmenter in
benchmarks/results/segmentation.json (a run replaces only the segmenters it ran); segmentation.md is
written from all of them. ``auto`` (the default) is timed as a whole: it runs unet and classical.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import cv2
import numpy as np

from floortopo.classes import to_paper_classes
from floortopo.datasets import R3D
from floortopo.errors import WeightsError
from floortopo.metrics import confusion, scores
from floortopo.segment import create_segmenter

RESULTS = Path(__file__).parent / "results"
PAPER_CEFRN = "paper's CEFRN row: wall IoU 0.8546, door IoU 0.7102"
WHOLE = ("classical", "auto")  # not a single network: no parameter count, one runtime


def evaluate(seg, ds) -> tuple[dict, dict, float]:
    cm512, cm_native, seconds = np.zeros((3, 3), np.int64), np.zeros((3, 3), np.int64), 0.0
    for sample in ds:
        truth = sample.paper_mask
        t0 = time.perf_counter()
        pred = to_paper_classes(seg.segment(sample.image))
        seconds += time.perf_counter() - t0
        cm_native += confusion(pred, truth)
        small = cv2.resize(sample.image, (512, 512), interpolation=cv2.INTER_AREA)
        cm512 += confusion(to_paper_classes(seg.segment(small)),
                           cv2.resize(truth, (512, 512), interpolation=cv2.INTER_NEAREST))
    return scores(cm512), scores(cm_native), seconds / len(ds)


def ms_at_512(name: str, params: dict, image: np.ndarray) -> dict:
    """Median of 3 timed segment() calls (after a warm-up) on one 512x512 plan, per runtime."""
    small = cv2.resize(image, (512, 512), interpolation=cv2.INTER_AREA)
    runtimes = ["-"] if name in WHOLE else ["torch", "onnx"]
    out = {}
    for runtime in runtimes:
        seg = create_segmenter(name, **params, **({} if runtime == "-" else {"runtime": runtime}))
        seg.segment(small)
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            seg.segment(small)
            times.append(time.perf_counter() - t0)
        out[runtime] = f"{1000 * float(np.median(times)):.0f}"
    return out


def row(name: str, protocol: str, s: dict, params: str, ms: str, ms512: dict) -> str:
    iou, pre, rec, fb = s["iou"], s["precision"], s["recall"], s["fbeta"]
    at512 = ms512.get("-") or f"{ms512['torch']} / {ms512['onnx']}"
    return (f"| {name} | {protocol} | {params} | {iou[0]:.4f} | {iou[1]:.4f} | {pre[1]:.4f} | {rec[1]:.4f} | "
            f"{fb[1]:.4f} | {iou[2]:.4f} | {pre[2]:.4f} | {rec[2]:.4f} | {fb[2]:.4f} | {s['miou']:.4f} | "
            f"{s['mfbeta']:.4f} | {ms} | {at512} |")


def made_how(config: dict) -> str:
    """The recipe, data, step and decision biases a weights folder records."""
    keys = ("recipe", "recipe_args", "data", "step", "class_bias", "history")
    return "; ".join(f"{k} {json.dumps(config[k])}" for k in keys if k in config)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--segmenters", default="classical,cefrn,unetpp")
    ap.add_argument("--weights", default="", help="name=FOLDER,... for networks trained outside the package")
    ap.add_argument("--r3d", default=str(Path(__file__).resolve().parents[2] / "shared" / "data" / "r3d"))
    args = ap.parse_args()
    weights = dict(w.split("=", 1) for w in args.weights.split(",") if w)
    ds = R3D(args.r3d, split="test")
    kept = RESULTS / "segmentation.json"
    runs = json.loads(kept.read_text()) if kept.exists() else {}
    for name in args.segmenters.split(","):
        params = {} if name in WHOLE else ({"weights": weights[name]} if name in weights else {})
        seg = create_segmenter(name, **params)
        try:
            s512, snat, sec = evaluate(seg, ds)
        except WeightsError as exc:
            runs[name] = {"rows": [], "note": f"- `{name}`: skipped — {exc}"}
            continue
        if name == "classical":
            n_params, note = "0", ""
        elif name == "auto":
            n_params, note = "1.96 + 0", ("- `auto`: its pixels are the shipped unet's (with its mirror pass); only its "
                                          "maps are chosen between unet and classical")
        else:
            n_params = f"{sum(p.numel() for p in seg._load()[0].parameters()) / 1e6:.2f}"
            note = f"- `{name}` weights: {made_how(seg._load()[1])}"
        ms512 = ms_at_512(name, params, ds[0].image)
        rows = [row(name, "512", s512, n_params, f"{sec * 1000:.0f}", ms512),
                row(name, "native", snat, n_params, f"{sec * 1000:.0f}", ms512)]
        runs[name] = {"rows": rows, "note": note, "command": f"--segmenters {args.segmenters}"}
        print(*rows, sep="\n")
    kept.write_text(json.dumps(runs, indent=1) + "\n")
    lines = ["# Table I on R3D test (53 plans)", "",
             "`python benchmarks/segmentation.py --segmenters NAMES`, 2-core CPU; each segmenter's rows are from its "
             "last run. Classes: background, wall, door (= R3D openings). 512: plan and truth resized to 512x512 "
             "(truth nearest); native: full resolution. ms/plan: mean segment() time per plan at native size "
             "(default runtime); ms @512: one 512x512 plan, torch / onnxruntime. R3D test is held out for every "
             f"segmenter here. For reference, the {PAPER_CEFRN}.",
             "", "| segmenter | protocol | params (M) | bg IoU | wall IoU | wall Pre | wall Rec | wall Fβ | door IoU | "
             "door Pre | door Rec | door Fβ | mIoU | mFβ | ms/plan | ms @512 |", "|" + "---|" * 16]
    for run in runs.values():
        lines += run["rows"]
    lines += ["", "Weights (shipped unless --weights named a folder):", ""] + [r["note"] for r in runs.values() if r["note"]]
    (RESULTS / "segmentation.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
