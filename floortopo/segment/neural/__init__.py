"""Neural segmenters (torch is imported only when one is built): CEFRN and the paper's baselines.

Weights live as ``model.safetensors`` plus ``config.json`` (the constructor arguments and how
inputs were scaled in training) in one folder; shipped weights are under ``floortopo/weights/``.
"""

from __future__ import annotations

import importlib

from ...errors import ConfigError, UnknownComponentError

#: name -> (module:class, paper parameter count in millions)
MODELS = {
    "cefrn": ("floortopo.segment.neural.cefrn:CEFRN", 4.40),
    "unet": ("floortopo.segment.neural.unet:UNet", None),  # light; not a paper baseline
    "unetpp": ("floortopo.segment.neural.baselines:UNetPP", 8.37),
    "unet3p": ("floortopo.segment.neural.baselines:UNet3P", 26.99),
    "dfpr": ("floortopo.segment.neural.baselines:DFPRNet", 28.91),
    "deeplabv3p": ("floortopo.segment.neural.baselines:DeepLabV3P", 45.83),
}


def create_model(name: str, **kwargs):
    """Build a network by name (no weights); unknown names list the valid ones."""
    if name not in MODELS:
        raise UnknownComponentError("model", name, MODELS)
    module, _, attr = MODELS[name][0].partition(":")
    cls = getattr(importlib.import_module(module), attr)
    try:
        return cls(**kwargs)
    except TypeError as exc:
        raise ConfigError(f"model {name!r}: {exc}") from None


def count_parameters(model) -> int:
    return sum(p.numel() for p in model.parameters())
