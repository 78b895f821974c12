"""OCR backends by name: ``rapidocr`` (default, offline PP-OCR ONNX models), ``tesseract``, ``none``.

Third parties add backends through the ``floortopo.ocr`` entry-point group (``module:Class``).
"""

from __future__ import annotations

import importlib

from ..errors import ConfigError, UnknownComponentError
from .base import OcrBackend, TextBox

ENTRY_POINT_GROUP = "floortopo.ocr"
BUILTIN = {
    "rapidocr": "floortopo.ocr.rapid:RapidOcrBackend",
    "tesseract": "floortopo.ocr.tesseract:TesseractBackend",
    "none": "floortopo.ocr.base:NoOcr",
}

__all__ = ["OcrBackend", "TextBox", "create_ocr", "ocr_names"]


def _registry() -> dict:
    from importlib.metadata import entry_points

    found = dict(BUILTIN)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, ep.value)
    return found


def ocr_names() -> list[str]:
    return sorted(_registry())


def create_ocr(name: str, **params) -> OcrBackend:
    reg = _registry()
    if name not in reg:
        raise UnknownComponentError("OCR backend", name, reg)
    module, _, attr = reg[name].partition(":")
    cls = getattr(importlib.import_module(module), attr)
    valid = cls.param_names()
    unknown = sorted(set(params) - set(valid))
    if unknown:
        raise ConfigError(f"OCR backend {name!r} has no parameter {unknown[0]!r}; valid: {', '.join(valid) or 'none'}")
    return cls(**params)
