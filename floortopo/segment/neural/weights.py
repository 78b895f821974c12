"""Saving and loading a trained network: ``model.safetensors`` + ``config.json``, on the CPU."""

from __future__ import annotations

import json
from pathlib import Path

from ...errors import WeightsError

SHIPPED = Path(__file__).resolve().parents[2] / "weights"


def save(model, folder, *, name: str, input_mode: str = "native", extra: dict | None = None,
         half: bool = False) -> None:
    """Write the weights and the constructor arguments (``model.config``) into ``folder``.

    ``half`` stores floating tensors as float16 (half the size; loading casts them back)."""
    from safetensors.torch import save_file

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    if half:
        state = {k: v.half() if v.is_floating_point() else v for k, v in state.items()}
    tmp = folder / "model.safetensors.tmp"
    save_file(state, str(tmp))
    tmp.replace(folder / "model.safetensors")
    config = {"model": name, "args": model.config, "input_mode": input_mode, **(extra or {})}
    (folder / "config.json").write_text(json.dumps(config, indent=1))


def load(folder):
    """(model in eval mode, config dict) from a weights folder; clear errors for missing or bad files."""
    import torch
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    from . import create_model

    folder = Path(folder)
    weights_path = folder / "model.safetensors"
    config = read_config(folder)
    if not weights_path.is_file():
        raise WeightsError(f"weights folder {folder} lacks {weights_path.name}")
    try:
        model = create_model(config["model"], **config["args"])
    except (ValueError, KeyError, TypeError) as exc:
        raise WeightsError(f"{folder / 'config.json'}: not a floortopo model config ({exc})") from None
    try:
        state = load_file(str(weights_path))
    except (SafetensorError, OSError, ValueError) as exc:
        raise WeightsError(f"{weights_path}: cannot read weights ({exc})") from None
    state = {k: v.float() if v.dtype == torch.float16 else v for k, v in state.items()}
    missing, unexpected = model.load_state_dict(state, strict=False)
    if missing or unexpected:
        raise WeightsError(f"{weights_path} does not fit {config['model']}: "
                           f"missing {list(missing)[:3]}, unexpected {list(unexpected)[:3]}")
    return model.eval(), config


def read_config(folder) -> dict:
    """A weights folder's ``config.json``; clear errors when it is missing or not a model config."""
    cfg_path = Path(folder) / "config.json"
    if not cfg_path.is_file():
        raise WeightsError(f"weights folder {folder} lacks {cfg_path.name}")
    try:
        config = json.loads(cfg_path.read_text())
    except ValueError as exc:
        raise WeightsError(f"{cfg_path}: not a floortopo model config ({exc})") from None
    if not isinstance(config, dict) or "model" not in config:
        raise WeightsError(f"{cfg_path}: not a floortopo model config (no 'model')")
    return config


def shipped(name: str) -> Path | None:
    folder = SHIPPED / name
    return folder if (folder / "model.safetensors").is_file() else None
