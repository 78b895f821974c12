"""Copy a training run's weights into the package (float16, about half the size) for offline use.

    python benchmarks/ship_weights.py runs/cefrn_cpu cefrn --calibrate r3d:../shared/data/r3d
    python benchmarks/ship_weights.py runs/unet unet --tile 768

Writes floortopo/weights/NAME/{model.safetensors, config.json, log.csv}; the config keeps the
run's recipe, data and step so the shipped file says how it was made. ``--calibrate DATA`` then sets
the per-class decision biases on the validation slice of DATA's train split (``calibrate_bias``).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from floortopo.segment.neural import weights as wio


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run", help="training run folder (model.safetensors + config.json)")
    ap.add_argument("name", help="segmenter name, e.g. cefrn")
    ap.add_argument("--calibrate", metavar="DATA", help="training data spec whose validation slice sets class_bias")
    ap.add_argument("--tile", type=int, help="the segmenter's default tile for these weights (the unet ships 768: "
                                             "2.6 s against 4.4 s at 512 for a 3 MP plan, same classes to 99.9 %)")
    args = ap.parse_args()
    model, config = wio.load(args.run)
    if config["model"] != args.name:
        raise SystemExit(f"{args.run} holds {config['model']!r}, not {args.name!r}")
    out = wio.SHIPPED / args.name
    extra = {k: v for k, v in config.items() if k not in ("model", "args", "input_mode")}
    if args.tile:
        extra["tile"] = args.tile
    wio.save(model, out, name=args.name, input_mode=config["input_mode"], extra=extra, half=True)
    if (Path(args.run) / "log.csv").is_file():
        shutil.copy(Path(args.run) / "log.csv", out / "log.csv")
    if args.calibrate:
        from floortopo.segment.neural.train import calibrate_bias

        extra["class_bias"] = calibrate_bias(out, args.calibrate)
    size = (out / "model.safetensors").stat().st_size / 2**20
    print(f"shipped {args.name} ({size:.1f} MiB) to {out}: {json.dumps(extra)}")


if __name__ == "__main__":
    main()
