"""Segmenters, selected by name. The registry holds import strings, so listing imports no torch.

Third parties register more through the ``floortopo.segmenters`` entry-point group, whose
values are ``module:Class`` strings of :class:`~floortopo.segment.base.Segmenter` subclasses.
"""

from __future__ import annotations

import importlib

from ..errors import ConfigError, UnknownComponentError

ENTRY_POINT_GROUP = "floortopo.segmenters"

#: name -> (import string, description, weights file or None); metadata here so listing is cheap
BUILTIN = {
    "classical": ("floortopo.segment.classical:ClassicalSegmenter",
                  "Classical CV: ink binarisation, wall-thickness filters, gap bridging for doors, "
                  "window symbols told apart. Needs no weights.", None),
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
    """``[{"name", "params", "weights", "description"}]`` for every registered segmenter."""
    out = []
    for name, (target, description, weights) in sorted(_registry().items()):
        params = None
        if name in BUILTIN and "torch" not in description.lower():
            params = segmenter_class(name).param_names()
        out.append({"name": name, "params": params, "weights": weights, "description": description})
    return out
