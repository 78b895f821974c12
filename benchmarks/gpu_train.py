"""A lent-GPU training run, prepared to fit one device call (see DEVELOPERS notes in the issue).

On this machine, before the call (the data does not travel by itself; R3D + CVC-FP are 43 MB of
the 64 MiB a call carries):
    mkdir -p benchmarks/_data && cp -r ../shared/data/r3d ../shared/data/cvc-fp benchmarks/_data/   # ignored
Then run on the device, e.g. with carry=["benchmarks/_data"]:
    python benchmarks/gpu_train.py --model cefrn --minutes 8 --out $OUT/cefrn
or the shipped unet warmed up again on all its sources (its config.json's data, paths under _data):
    python benchmarks/gpu_train.py --model unet --recipe cpu --init-from floortopo/weights/unet \
        --steps 30000 --lr 2e-4 --resize512-share 0.2 --rotate-share 0.3 --minutes 9 --out $OUT/unet \
        --data "r3d:benchmarks/_data/r3d@2,cvc-fp:benchmarks/_data/cvc-fp@2,synth:varied-filled+grey+coloured+hatched+outline+hairline+faint:420@3.5,synth:hospital:40@0.5,synth:residential:40@0.5"
It trains for at most ``--minutes``, checkpoints, and writes float16 weights (CEFRN: 8.9 MB, under
the 16 MB return limit) plus log.csv/log.png into --out. A later call with --resume and the returned
folder carried goes on from there.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from floortopo.segment.neural import weights as wio  # noqa: E402
from floortopo.segment.neural.train import train  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="cefrn")
    ap.add_argument("--data", default="r3d:benchmarks/_data/r3d")
    ap.add_argument("--recipe", default="paper")
    ap.add_argument("--minutes", type=float, default=8.0)
    ap.add_argument("--out", required=True)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--init-from", help="weights folder to warm-start from (see floortopo train --init-from)")
    ap.add_argument("--steps", type=int)
    ap.add_argument("--lr", type=float)
    ap.add_argument("--resize512-share", type=float)
    ap.add_argument("--rotate-share", type=float)
    args = ap.parse_args()
    import torch

    device = "cuda" if torch.cuda.is_available() else "cpu"
    torch.backends.cudnn.benchmark = True
    out = train(model_name=args.model, data=args.data, out=args.out, recipe=args.recipe, val_every=2000,
                resume=args.resume, device=device, max_minutes=args.minutes, progress=False,
                init_from=args.init_from, steps=args.steps, lr=args.lr, resize512_share=args.resize512_share,
                rotate_share=args.rotate_share)
    model, config = wio.load(out)
    wio.save(model, out, name=args.model, input_mode=config["input_mode"], half=True,
             extra={k: v for k, v in config.items() if k not in ("model", "args", "input_mode")})
    (Path(out) / "optimizer.pt").unlink(missing_ok=True)  # too big to return; resume restarts Adam's moments


if __name__ == "__main__":
    main()
