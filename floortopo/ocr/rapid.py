"""RapidOCR backend: PP-OCR models as ONNX, bundled in the ``rapidocr`` wheel (no download)."""

from __future__ import annotations

import numpy as np

from ..errors import MissingDependencyError
from .base import OcrBackend, TextBox


#: the narrowest line the recogniser reads (px at its 48 px height). Chosen on the timing plan and
#: the tuning plans for names (synthetic seeds 5000 / 9600, Cleveland): the 1 MP plan's recognition
#: 0.97 -> 0.61 s, names 261 -> 262 of 302 and 25 of 44 as before (160: 0.49 s, 262 and 24; 96: 259)
REC_WIDTH = 224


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
            # the recogniser pads every line to at least REC_WIDTH px at 48 px high (RapidOCR: 320, so
            # a room number of 2:1 is read as wide as a 7:1 line); only wider lines widen a batch
            self._engine = RapidOCR(params={"Global.log_level": "critical", "Rec.rec_img_shape": [3, 48, REC_WIDTH]})
        return self._engine

    def _read(self, rgb: np.ndarray) -> list[TextBox]:
        result = self._engine_once()(rgb)
        if result.boxes is None or result.txts is None:
            return []
        return [TextBox(str(t), tuple(map(tuple, np.asarray(b, float))), float(s))
                for t, b, s in zip(result.txts, result.boxes, result.scores)]
