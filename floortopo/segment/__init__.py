"""Segmenters, selected by name. The registry holds import strings, so listing imports no torch.

Third parties register more through the ``floortopo.segmenters`` entry-point group, whose
values are ``module:Class`` strings of :class:`~floortopo.segment.base.Segmenter` subclasses.
"""

from __future__ import annotations

import importlib

from ..errors import ConfigError, UnknownComponentError

ENTRY_POINT_GROUP = "floortopo.segmenters"

#: name -> (import string, description, weights file or None); metadata here so listing is cheap
_NEURAL = "floortopo.segment.neural.segmenter:"
_NEURAL_PARAMS = ["weights", "runtime", "tile", "overlap", "flips", "map_min_side", "map_max_side", "map_darken_ink",
                  "map_bolder"]
BUILTIN = {
    "classical": ("floortopo.segment.classical:ClassicalSegmenter",
                  "Classical CV: ink binarisation, wall-thickness filters, gap bridging for doors, "
                  "window symbols told apart. Needs no weights.", None),
    "auto": ("floortopo.segment.auto:AutoSegmenter", "Runs classical and unet (unet at more than one size, "
             "and with faint ink darkened) and keeps the map that holds together best (the most spaces "
             "joined by doors); its pixels are unet's.", None),
    "cefrn": (_NEURAL + "CEFRNSegmenter", "CEFRN (torch; 4.40 M parameters).", "cefrn"),
    "unet": (_NEURAL + "UNetSegmenter", "Light U-Net (torch; 1.96 M parameters), trained on R3D, CVC-FP and "
                                        "varied synthetic drawing styles.", "unet"),
    "unetpp": (_NEURAL + "UNetPPSegmenter", "UNet++ baseline (torch).", "unetpp"),
    "unet3p": (_NEURAL + "UNet3PSegmenter", "UNet3+ baseline (torch).", "unet3p"),
    "dfpr": (_NEURAL + "DFPRSegmenter", "DFPR-like multi-task baseline, VGG-16 (torch).", "dfpr"),
    "deeplabv3p": (_NEURAL + "DeepLabV3PSegmenter", "DeepLabV3+, ResNet-101 (torch).", "deeplabv3p"),
}


def _registry() -> dict:
    from importlib.metadata import entry_points

    found = dict(BUILTIN)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, (ep.value, f"plug-in from {ep.dist.name if ep.dist else 'unknown'}", None))
    return found


def segmenter_class(name: str):
    reg = _registry()
    if name not in reg:
        raise UnknownComponentError("segmenter", name, reg)
    module, _, attr = reg[name][0].partition(":")
    return getattr(importlib.import_module(module), attr)


def create_segmenter(name: str, **params):
    """Build a segmenter by name; unknown parameters are an error that lists the valid ones."""
    cls = segmenter_class(name)
    valid = cls.param_names()
    unknown = sorted(set(params) - set(valid))
    if unknown:
        raise ConfigError(f"segmenter {name!r} has no parameter {unknown[0]!r}; valid: {', '.join(valid) or 'none'}")
    return cls(**params)


def list_segmenters() -> list[dict]:
    """``[{"name", "params", "weights", "description"}]`` for every registered segmenter.

    ``weights`` is the shipped weights folder, or None (none needed, or none shipped). Neural
    entries are described from metadata, so listing imports no torch.
    """
    from pathlib import Path

    shipped = Path(__file__).resolve().parents[1] / "weights"
    out = []
    for name, (target, description, weights) in sorted(_registry().items()):
        if target.startswith(_NEURAL):
            params = list(_NEURAL_PARAMS)
            folder = shipped / weights
            weights = str(folder) if (folder / "model.safetensors").is_file() else None
        else:
            params = segmenter_class(name).param_names() if name in BUILTIN else None
        out.append({"name": name, "params": params, "weights": weights, "description": description})
    return out
