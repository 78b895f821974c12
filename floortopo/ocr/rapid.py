"""RapidOCR backend: PP-OCR models as ONNX, bundled in the ``rapidocr`` wheel (no download)."""

from __future__ import annotations

import numpy as np

from ..errors import MissingDependencyError
from .base import OcrBackend, TextBox


class RapidOcrBackend(OcrBackend):
    name = "rapidocr"

    def __init__(self, *, tile: int = 1600, overlap: int = 160, min_score: float = 0.5):
        super().__init__(tile=tile, overlap=overlap, min_score=min_score)
        self._engine = None

    def _engine_once(self):
        if self._engine is None:
            try:
                from rapidocr import RapidOCR
            except ImportError:
                raise MissingDependencyError("rapidocr", "the rapidocr OCR backend", "pip install rapidocr==3.10.0") from None
            self._engine = RapidOCR(params={"Global.log_level": "critical"})
        return self._engine

    def _read(self, rgb: np.ndarray) -> list[TextBox]:
        result = self._engine_once()(rgb)
        if result.boxes is None or result.txts is None:
            return []
        return [TextBox(str(t), tuple(map(tuple, np.asarray(b, float))), float(s))
                for t, b, s in zip(result.txts, result.boxes, result.scores)]
