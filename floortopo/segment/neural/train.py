"""Training: the paper's recipe as the default, a CPU recipe, checkpoints, resume, CSV log, plot.

Recipes (``RECIPES``):
- ``paper``: inputs resized to 512x512, batch 1, Adam lr 1e-4 fixed, 40k iterations, recall loss.
- ``cpu``: random 256-px crops at native scale, each axis rescaled 0.7-1.5x (three in ten crops hold a
  door, the rare class), batch 4, Adam lr 1e-3 with cosine decay to 1e-5, recall loss + cross-entropy,
  bfloat16 autocast and channels-last (about 3x faster than float32 on a CPU with AMX / AVX-512 BF16;
  float32 on a CPU without AVX-512, where bf16 is ten times slower) — what 2 CPU cores can do in a
  session. ``--resize512-share`` cuts that share of the crops from whole plans resized to 512x512
  instead, the scale the paper's test protocol sees.
Validation uses the last tenth of the **train** split (never the test split); so does
``calibrate_bias``, which sets the per-class decision biases the segmenter applies.
"""

from __future__ import annotations

import csv
import json
import shutil
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from ...classes import to_paper_classes
from ...errors import ConfigError


@dataclass(frozen=True)
class Recipe:
    input_mode: str  # "resize512" or "native"
    crop: int
    batch: int
    lr: float
    final_lr: float
    steps: int
    loss: str = "recall"
    door_focus: float = 0.0  # share of crops placed around a door pixel
    precision: str = "fp32"  # "fp32" or "bf16" (autocast)
    scale: tuple[float, float] = (1.0, 1.0)  # each axis resized by a random factor in this range
    resize512_share: float = 0.0  # share of native-mode crops cut from the whole plan resized to 512x512
    rotate_share: float = 0.0  # share of crops turned by a random angle (plans are not all drawn square)


RECIPES = {
    "paper": Recipe("resize512", 512, 1, 1e-4, 1e-4, 40_000),
    # scale: R3D plans are 0.6-1.5x their native size per axis under the 512x512 protocol
    "cpu": Recipe("native", 256, 4, 1e-3, 1e-5, 3_000, loss="recall+ce", door_focus=0.3, precision="bf16",
                  scale=(0.7, 1.5)),
}


@dataclass
class TrainingData:
    """Plans to train on, from one or more sources (the parts of a ``--data`` spec).

    Each source keeps its last tenth for validation; crops are drawn from a source picked by its
    weight, then from a plan of that source's training part."""

    images: list  # (H, W, 3) uint8, paper levelled, at most MAX_SIDE px a side
    masks: list  # (H, W) uint8, the paper's three classes
    rooms: list  # room types or None
    sources: list  # (name, weight, train indices, validation indices)

    def pick(self, rng, n: int) -> list[int]:
        """``n`` training plan indices: one source by weight, then a plan of it, for each."""
        if len(self.sources) == 1:  # as single-source runs always drew them
            return list(rng.choice(self.sources[0][2], size=n))
        w = np.array([s[1] for s in self.sources], float)
        picks = rng.choice(len(self.sources), size=n, p=w / w.sum())
        return [int(rng.choice(self.sources[k][2])) for k in picks]


#: the working resolution of plans too large to take whole: their longer side is brought down to
#: this (networks see walls and doors at the scale they were trained on; large scans of 300 dpi
#: have walls 30 px thick); the segmenter does the same at inference (``max_side`` in config.json)
MAX_SIDE = 2048


def load_training_data(spec: str, *, seed: int = 0) -> TrainingData:
    """Comma-separated sources, each optionally ``@WEIGHT`` (default 1): ``r3d:PATH`` (its train
    split), ``cvc-fp:PATH`` (all 81 plans; its validation families last), ``synth:STYLE:N`` for
    STYLE hospital, residential or varied (wall families in turn), ``synth:varied-F1+F2:N`` (only
    those wall families); generated with seed ``1000 + seed``. Images are levelled to white paper as
    the segmenter sees them, brought within :data:`MAX_SIDE`; masks in the paper's 3 classes."""
    images, masks, rooms, sources = [], [], [], []
    for part in spec.split(","):
        body, _, weight = part.partition("@")
        try:
            weight = float(weight) if weight else 1.0
        except ValueError:
            raise ConfigError(f"a source's weight must be a number, got {part!r}") from None
        start = len(images)
        for image, mask, room in _source(body, seed):
            image, mask, room = _within(image, mask, room, MAX_SIDE)
            images.append(image)
            masks.append(mask)
            rooms.append(room)
        n = len(images) - start
        if n == 0:
            raise ConfigError(f"no training data in {body!r}")
        n_val = _held_out(n)
        idx = list(range(start, len(images)))
        sources.append((body, weight, idx[:n - n_val], idx[n - n_val:]))
    return TrainingData(images, masks, rooms, sources)


def _source(body: str, seed: int):
    """(levelled image, paper-class mask, room types or None) of each plan of one source."""
    from ...datasets import R3D
    from ...datasets.cvcfp import CVCFP, VALIDATION_FAMILIES, style_family
    from ...imageio import level_paper
    from ...synth import STYLES, generate_plan
    from ...synth.styles import WALL_FAMILIES

    kind, _, rest = body.partition(":")
    if kind == "r3d":
        for s in R3D(rest, split="train"):
            yield level_paper(s.image), to_paper_classes(s.mask), s.room_types
    elif kind == "cvc-fp":
        ds = CVCFP(rest, with_maps=False)
        ds.ids = sorted(ds.ids, key=lambda i: style_family(i) in VALIDATION_FAMILIES)  # validation last
        for s in ds:
            yield level_paper(s.image), to_paper_classes(s.mask), None
    elif kind == "synth":
        style, _, n = rest.partition(":")
        style, _, only = style.partition("-")
        families = only.split("+") if only else list(WALL_FAMILIES)
        if style not in STYLES or (only and style != "varied"):
            raise ConfigError(f"synthetic training data must be synth:STYLE:N with STYLE one of {STYLES} "
                              f"(or varied-FAMILY+FAMILY), got {body!r}")
        for i in range(int(n or 20)):
            family = families[i % len(families)] if style == "varied" else None
            plan = generate_plan(style, seed=1000 + seed, index=i, family=family)
            yield level_paper(plan.image), to_paper_classes(plan.mask), None
    else:
        raise ConfigError(f"training data must be r3d:PATH, cvc-fp:PATH or synth:STYLE:N, got {body!r}")


def _within(image, mask, rooms, max_side: int):
    """A plan brought down (area interpolation; nearest for labels) until its longer side is at most
    ``max_side``."""
    import cv2

    f = max_side / max(mask.shape)
    if f >= 1:
        return image, mask, rooms
    size = (max(1, round(mask.shape[1] * f)), max(1, round(mask.shape[0] * f)))
    return (cv2.resize(image, size, interpolation=cv2.INTER_AREA), cv2.resize(mask, size, interpolation=cv2.INTER_NEAREST),
            None if rooms is None else cv2.resize(rooms, size, interpolation=cv2.INTER_NEAREST))


def _sample(rng, image, mask, rooms, recipe: Recipe):
    import cv2

    # the rng is drawn only when a share is set, so older recipes replay the same crops
    whole = recipe.input_mode == "resize512" or (recipe.resize512_share > 0 and rng.random() < recipe.resize512_share)
    if whole:
        image = cv2.resize(image, (512, 512), interpolation=cv2.INTER_AREA)
        mask = cv2.resize(mask, (512, 512), interpolation=cv2.INTER_NEAREST)
        rooms = None if rooms is None else cv2.resize(rooms, (512, 512), interpolation=cv2.INTER_NEAREST)
    elif recipe.scale != (1.0, 1.0):
        fx, fy = rng.uniform(*recipe.scale, size=2)
        image = cv2.resize(image, None, fx=fx, fy=fy, interpolation=cv2.INTER_AREA if fx * fy < 1 else cv2.INTER_LINEAR)
        mask = cv2.resize(mask, None, fx=fx, fy=fy, interpolation=cv2.INTER_NEAREST)
        rooms = None if rooms is None else cv2.resize(rooms, None, fx=fx, fy=fy, interpolation=cv2.INTER_NEAREST)
    s = recipe.crop
    h, w = mask.shape
    if h < s or w < s:  # pad with paper
        ph, pw = max(0, s - h), max(0, s - w)
        image = np.pad(image, ((0, ph), (0, pw), (0, 0)), constant_values=255)
        mask = np.pad(mask, ((0, ph), (0, pw)))
        rooms = None if rooms is None else np.pad(rooms, ((0, ph), (0, pw)))
        h, w = mask.shape
    y, x = _crop_corner(rng, mask, s, recipe.door_focus)
    if recipe.rotate_share > 0 and rng.random() < recipe.rotate_share:
        image, mask, rooms = _turned_crop(image, mask, rooms, y, x, s, float(rng.uniform(-45, 45)))
    else:
        image, mask = image[y:y + s, x:x + s], mask[y:y + s, x:x + s]
        rooms = None if rooms is None else rooms[y:y + s, x:x + s]
    k = int(rng.integers(4))
    flip = rng.random() < 0.5
    out = []
    for a in (image, mask, rooms):
        if a is None:
            out.append(None)
            continue
        a = np.rot90(a, k)
        out.append(np.ascontiguousarray(a[:, ::-1] if flip else a))
    return out


def _turned_crop(image, mask, rooms, y: int, x: int, s: int, angle: float):
    """The s-px crop at (y, x) turned ``angle`` degrees about its centre, cut from a window wide enough
    that no corner comes from outside the plan where the plan goes on (paper fills the rest)."""
    import cv2

    pad = int(np.ceil(s * 0.21)) + 1  # (sqrt(2) - 1) / 2 of the side, either way
    h, w = mask.shape
    y0, x0, y1, x1 = y - pad, x - pad, y + s + pad, x + s + pad
    src = (max(0, y0), max(0, x0), min(h, y1), min(w, x1))
    out = []
    for a, fill in ((image, 255), (mask, 0), (rooms, 0)):
        if a is None:
            out.append(None)
            continue
        win = np.full((y1 - y0, x1 - x0) + a.shape[2:], fill, a.dtype)
        win[src[0] - y0:src[2] - y0, src[1] - x0:src[3] - x0] = a[src[0]:src[2], src[1]:src[3]]
        m = cv2.getRotationMatrix2D(((x1 - x0) / 2, (y1 - y0) / 2), angle, 1.0)
        flags = cv2.INTER_LINEAR if a is image else cv2.INTER_NEAREST
        turned = cv2.warpAffine(win, m, (x1 - x0, y1 - y0), flags=flags, borderValue=(fill,) * 3 if a.ndim == 3 else fill)
        out.append(np.ascontiguousarray(turned[pad:pad + s, pad:pad + s]))
    return out


def _crop_corner(rng, mask, s: int, door_focus: float) -> tuple[int, int]:
    """Top-left corner of an s-px crop: uniform, or (with probability ``door_focus``) so that a random
    door pixel lies somewhere inside it."""
    h, w = mask.shape
    if door_focus > 0 and rng.random() < door_focus:
        ys, xs = np.nonzero(mask == 2)
        if len(ys):
            i = int(rng.integers(len(ys)))
            y = int(np.clip(ys[i] - rng.integers(s), 0, h - s))
            x = int(np.clip(xs[i] - rng.integers(s), 0, w - s))
            return y, x
    return int(rng.integers(0, h - s + 1)), int(rng.integers(0, w - s + 1))


def train(*, model_name: str, data: str, out, recipe: str = "cpu", steps: int | None = None,
          val_every: int = 200, seed: int = 0, resume: bool = False, threads: int | None = None,
          model_args: dict | None = None, progress: bool = True, device: str = "cpu",
          max_minutes: float | None = None, precision: str | None = None, lr: float | None = None,
          restart: bool = False, resize512_share: float | None = None, rotate_share: float | None = None,
          loss: str | None = None, init_from=None, log=print) -> Path:
    """Train ``model_name`` and write checkpoints under ``out`` (``model.safetensors`` +
    ``config.json`` + ``optimizer.pt`` + ``state.json``), a CSV log and a plot. Returns ``out``.

    ``max_minutes`` stops early (after a checkpoint) so a run fits a lease; ``--resume`` goes on.
    ``precision`` ("fp32" / "bf16") overrides the recipe's; weights are kept in float32 either way.
    Left unset, a recipe's bf16 trains in fp32 on a CPU without AVX-512 (:func:`fast_bf16`).
    ``lr`` overrides the recipe's peak learning rate. ``restart`` (with ``resume``) begins a new cosine
    cycle at the resumed step (a warm restart, SGDR-style) that ends at ``steps``; without it a resumed
    run goes on along the cycle it was on (``state.json`` keeps the cycle's start and peak).
    ``resize512_share`` overrides the share of crops cut from whole plans resized to 512x512 (the
    paper's test protocol) instead of native-scale ones; ``rotate_share`` the share turned by a random
    angle (-45 to 45 degrees, on top of the quarter turns and flips every crop gets); ``loss`` the
    recipe's loss (a key of :data:`~floortopo.segment.neural.losses.LOSSES`). ``init_from`` (a weights
    folder, the shipped ones among them) is a warm start: its weights, a fresh Adam state and a new
    cosine cycle from its step to ``steps``, its ``log.csv`` carried on in ``out``."""
    import torch

    from . import create_model
    from . import weights as wio

    if recipe not in RECIPES:
        raise ConfigError(f"recipe must be one of {sorted(RECIPES)}, got {recipe!r}")
    rec = RECIPES[recipe] if steps is None else replace(RECIPES[recipe], steps=steps)
    if precision is not None:
        if precision not in ("fp32", "bf16"):
            raise ConfigError(f"precision must be fp32 or bf16, got {precision!r}")
        rec = replace(rec, precision=precision)
    elif rec.precision == "bf16" and device == "cpu" and not fast_bf16():
        rec = replace(rec, precision="fp32")
        log(f"training in fp32: bf16 on this CPU ({torch.backends.cpu.get_cpu_capability()}, no AVX-512) "
            "is about ten times slower")
    if loss is not None:
        from .losses import LOSSES

        if loss not in LOSSES:
            raise ConfigError(f"loss must be one of {sorted(LOSSES)}, got {loss!r}")
        rec = replace(rec, loss=loss)
    if restart and not resume:
        raise ConfigError("restart begins a new cycle from a checkpoint: pass resume (--resume) too")
    if init_from is not None and resume:
        raise ConfigError("init_from starts from other weights, resume goes on with out's: pass one of them")
    if lr is not None:
        if not lr > 0:
            raise ConfigError(f"lr must be > 0, got {lr!r}")
        rec = replace(rec, lr=lr)
    for name, share in (("resize512_share", resize512_share), ("rotate_share", rotate_share)):
        if share is not None:
            if not 0 <= share <= 1:
                raise ConfigError(f"{name} must be in [0, 1], got {share!r}")
            rec = replace(rec, **{name: share})
    if threads:
        torch.set_num_threads(threads)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    out = Path(out)
    warm = _warm_start(init_from, model_name) if init_from is not None else None  # before the data: fail early
    out.mkdir(parents=True, exist_ok=True)
    data_set = load_training_data(data, seed=seed)
    images, masks, rooms = data_set.images, data_set.masks, data_set.rooms
    model = prepare_model(warm[0] if warm else create_model(model_name, **(model_args or {})), device, rec)
    opt = torch.optim.Adam(model.parameters(), lr=rec.lr)
    start = cycle_start = 0
    carried = False  # the warm start's log.csv, carried on in out
    if warm:
        start = cycle_start = warm[1]
        rng = np.random.default_rng(seed + start)
        carried = (Path(init_from) / "log.csv").is_file()
        if carried and Path(init_from).resolve() != out.resolve():
            shutil.copy(Path(init_from) / "log.csv", out / "log.csv")
        log(f"warm start from {init_from} at step {start}, new cosine cycle to step {rec.steps}")
    if resume and (out / "state.json").is_file():
        model, _ = wio.load(out)
        model = prepare_model(model, device, rec)
        opt = torch.optim.Adam(model.parameters(), lr=rec.lr)
        if (out / "optimizer.pt").is_file():  # absent after a GPU run returned its weights only
            opt.load_state_dict(torch.load(out / "optimizer.pt", weights_only=True))
        state = json.loads((out / "state.json").read_text())
        start = state["step"]
        cycle_start = start if restart else state.get("cycle_start", 0)
        if lr is None and "lr" in state:
            rec = replace(rec, lr=state["lr"])
        rng = np.random.default_rng(seed + start)
        log(f"resumed at step {start}" + (f", new cosine cycle to step {rec.steps}" if restart else ""))
    if start >= rec.steps:
        raise ConfigError(f"steps must be more than the checkpoint's {start}, got {rec.steps}" if start
                          else f"steps must be > 0, got {rec.steps}")

    def sched(step: int) -> float:  # cosine from lr to final_lr over the cycle (constant when they are equal)
        t = min(1.0, (step - cycle_start) / (rec.steps - cycle_start))
        return float(rec.final_lr + 0.5 * (rec.lr - rec.final_lr) * (1 + np.cos(np.pi * t)))
    log_path = out / "log.csv"
    new_log = not ((resume or carried) and log_path.is_file())  # never another run's log left in out
    with open(log_path, "w" if new_log else "a", newline="") as fh:
        writer = csv.writer(fh)
        if new_log:
            writer.writerow(["step", "loss", "lr", "val_wall_iou", "val_door_iou", "seconds"])
        t0 = time.perf_counter()
        bar = _progress(range(start, rec.steps), progress)
        for step in bar:
            model.train()
            for g in opt.param_groups:
                g["lr"] = sched(step)
            batch = [_sample(rng, images[i], masks[i], rooms[i], rec) for i in data_set.pick(rng, rec.batch)]
            x = torch.from_numpy(np.stack([b[0] for b in batch]).astype(np.float32) / 255).permute(0, 3, 1, 2)
            y = torch.from_numpy(np.stack([b[1] for b in batch]).astype(np.int64))
            x, y = x.to(device), y.to(device)
            room_y = None
            if all(b[2] is not None for b in batch):
                room_y = torch.from_numpy(np.stack([b[2] for b in batch]).astype(np.int64)).to(device)
            loss = train_step(model, opt, x, y, rec, room_target=room_y)
            val = ("", "")
            out_of_time = max_minutes is not None and time.perf_counter() - t0 > 60 * max_minutes
            last = step + 1 == rec.steps or out_of_time
            if (step + 1) % val_every == 0 or last:
                val = _validate(model, data_set, rec, device)
                extra = {"recipe": recipe, "recipe_args": asdict(rec), "data": data, "step": step + 1}
                if len(data_set.sources) > 1 or model_name == "unet":  # trained at the working resolution
                    extra["max_side"] = MAX_SIDE
                wio.save(model, out, name=model_name, input_mode=rec.input_mode, extra=extra)
                torch.save(opt.state_dict(), out / "optimizer.pt")
                (out / "state.json").write_text(json.dumps({"step": step + 1, "cycle_start": cycle_start,
                                                            "lr": rec.lr}))
                log(f"step {step + 1}: loss {loss.item():.4f}, val wall IoU {val[0]:.3f}, door IoU {val[1]:.3f}")
            writer.writerow([step + 1, f"{loss.item():.5f}", f"{sched(step):.2e}", *[f"{v:.4f}" if v != "" else ""
                                                                                  for v in val],
                             f"{time.perf_counter() - t0:.1f}"])
            fh.flush()
            if out_of_time:
                log(f"stopped after {max_minutes} minutes at step {step + 1}; --resume goes on")
                break
    plot_log(log_path, out / "log.png")
    return out


def _warm_start(folder, model_name: str) -> tuple:
    """(model, step) of the weights in ``folder``, which must hold ``model_name``."""
    from . import weights as wio

    model, config = wio.load(folder)
    if config["model"] != model_name:
        raise ConfigError(f"init_from must hold {model_name!r} weights; {folder} holds {config['model']!r}")
    return model, int(config.get("step", 0))


def fast_bf16() -> bool:
    """Whether this CPU autocasts to bfloat16 faster than it trains in float32: oneDNN has bf16 kernels
    for AVX-512 only; on an AVX2 CPU a unet step took 10.9 s in bf16 against 1.1 s in fp32."""
    import torch

    return torch.backends.cpu.get_cpu_capability().startswith("AVX512")


def prepare_model(model, device: str, rec: Recipe):
    """The model on ``device``, channels-last where the recipe trains in bfloat16."""
    import torch

    model = model.to(device)
    return model.to(memory_format=torch.channels_last) if rec.precision == "bf16" else model


def train_step(model, opt, x, y, rec: Recipe, *, room_target=None):
    """One optimiser step as ``rec`` trains (precision, loss, deep supervision); returns the loss."""
    import torch

    from .losses import supervised_loss

    bf16 = rec.precision == "bf16"
    if bf16:
        x = x.contiguous(memory_format=torch.channels_last)
    with torch.autocast(device_type=x.device.type, dtype=torch.bfloat16, enabled=bf16):
        logp = model(x)
    loss = supervised_loss(model, logp.float(), y, kind=rec.loss, room_target=room_target)
    opt.zero_grad()
    loss.backward()
    opt.step()
    return loss


def _progress(it, enabled: bool):
    if not enabled:
        return it
    try:
        from tqdm import tqdm
    except ImportError:
        return it
    return tqdm(it, desc="train", unit="step")


def _validate(model, data: TrainingData, rec: Recipe, device: str = "cpu"):
    """Wall and door IoU on each source's held-out plans, predicted whole (native) or at 512 (paper),
    in float32; averaged over the sources, so a source of large plans does not outweigh the rest."""
    from ...metrics import scores

    walls, doors = [], []
    for _, _, _, val_idx in data.sources:
        cm = _confusion_on(model, [data.images[i] for i in val_idx], [data.masks[i] for i in val_idx], rec, device)
        s = scores(cm)
        walls.append(float(s["iou"][1]))
        doors.append(float(s["iou"][2]))
    return float(np.mean(walls)), float(np.mean(doors))


def _confusion_on(model, images, masks, rec: Recipe, device: str):
    import cv2
    import torch

    from ...metrics import confusion

    model.eval()
    cm = np.zeros((3, 3), np.int64)
    with torch.inference_mode():
        for image, mask in zip(images, masks):
            if rec.input_mode == "resize512":
                image = cv2.resize(image, (512, 512), interpolation=cv2.INTER_AREA)
                mask = cv2.resize(mask, (512, 512), interpolation=cv2.INTER_NEAREST)
            h, w = mask.shape
            H, W = -(-h // 16) * 16, -(-w // 16) * 16
            x = np.full((H, W, 3), 255, np.uint8)
            x[:h, :w] = image
            # float32, as the segmenter runs: bfloat16 inference scored walls far lower (0.43 vs 0.93 IoU)
            logp = model(torch.from_numpy(x.astype(np.float32) / 255).permute(2, 0, 1)[None].to(device))
            cm += confusion(logp[0].argmax(0).cpu().numpy()[:h, :w], mask)
    return cm


def _held_out(n: int) -> int:
    """How many of ``n`` training plans (the last ones) are kept for validation: a tenth."""
    return max(1, n // 10)


def validation_slice(data: str):
    """(images, masks) that ``train`` holds out of ``data`` for validation (every source's)."""
    d = load_training_data(data)
    held = [i for _, _, _, val in d.sources for i in val]
    return [d.images[i] for i in held], [d.masks[i] for i in held]


def calibrate_bias(folder, data: str, *, grid=np.arange(-4.0, 4.01, 0.25)) -> list[float]:
    """Per-class biases added to the log-probabilities before the argmax, chosen on the validation
    slice of ``data`` (train split) to maximise wall IoU + door IoU, and written into the weights'
    ``config.json`` as ``class_bias``. A loss that favours recall over-predicts the rare classes;
    this moves the decision back without retraining. Returns the biases."""
    from ...metrics import confusion, scores
    from .. import create_segmenter
    from . import weights as wio
    from .segmenter import log_probs

    seg = create_segmenter(wio.read_config(folder)["model"], weights=str(folder))
    _, config = seg._load()  # the one load: validates the folder, gives its config
    images, masks = validation_slice(data)
    logp = [log_probs(p) for p in seg._predict_all(images, batch=4, flips=seg._flips())]  # images are levelled already
    # pixels whose background wins by more than any bias can change are counted once, as background
    margin = float(grid.max() - grid.min())
    flat = np.concatenate([lp.reshape(3, -1) for lp in logp], 1)
    truth = np.concatenate([m.ravel() for m in masks])
    fixed = flat[0] - flat[1:].max(0) > margin
    base = confusion(np.zeros(int(fixed.sum()), np.uint8), truth[fixed])
    flat, truth = flat[:, ~fixed], truth[~fixed]

    def objective(bias):
        s = scores(base + confusion((flat + np.asarray(bias)[:, None]).argmax(0), truth))
        return float(s["iou"][1] + s["iou"][2])

    bias = [0.0, 0.0, 0.0]
    for _ in range(2):  # coordinate search: wall, then door, twice
        for c in (1, 2):
            bias[c] = float(max(grid, key=lambda b: objective([*bias[:c], b, *bias[c + 1:]])))
    config["class_bias"] = bias
    (Path(folder) / "config.json").write_text(json.dumps(config, indent=1))
    return bias


def plot_log(csv_path, png_path) -> None:
    """Loss (grey) and validation wall / door IoU (blue / red) against step, drawn with OpenCV."""
    import cv2

    from ...imageio import save_png

    rows = list(csv.DictReader(open(csv_path)))
    if not rows:
        return
    steps = np.array([int(r["step"]) for r in rows], float)
    loss = np.array([float(r["loss"]) for r in rows])
    val = [(int(r["step"]), float(r["val_wall_iou"]), float(r["val_door_iou"])) for r in rows if r["val_wall_iou"]]
    W, H, m = 800, 400, 40
    img = np.full((H, W, 3), 255, np.uint8)
    sx = lambda s: int(m + (s - steps.min()) / max(1.0, np.ptp(steps)) * (W - 2 * m))
    sy = lambda v, top: int(H - m - v / max(top, 1e-9) * (H - 2 * m))
    cv2.rectangle(img, (m, m), (W - m, H - m), (0, 0, 0), 1)
    k = min(25, len(loss))
    smooth = np.convolve(np.pad(loss, (k // 2, k - 1 - k // 2), mode="edge"), np.ones(k) / k, mode="valid")
    top = float(np.percentile(smooth, 99)) or 1.0
    pts = np.array([(sx(s), sy(min(v, top), top)) for s, v in zip(steps, smooth)], np.int32)
    cv2.polylines(img, [pts], False, (150, 150, 150), 1, cv2.LINE_AA)
    for k, colour in ((1, (40, 120, 230)), (2, (220, 40, 40))):
        if len(val) > 1:
            pts = np.array([(sx(v[0]), sy(v[k], 1.0)) for v in val], np.int32)
            cv2.polylines(img, [pts], False, colour, 2, cv2.LINE_AA)
    cv2.putText(img, "loss (grey, scaled)  val wall IoU (blue)  val door IoU (red), IoU axis 0..1", (m, 25),
                cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, f"step {int(steps.min())}..{int(steps.max())}", (m, H - 12), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                (0, 0, 0), 1, cv2.LINE_AA)
    save_png(png_path, img)


def recipe_dict(name: str) -> dict:
    return asdict(RECIPES[name])
