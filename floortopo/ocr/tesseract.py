"""Tesseract backend: runs the ``tesseract`` binary (TSV output), when it is installed."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ..errors import MissingDependencyError
from .base import OcrBackend, TextBox


class TesseractBackend(OcrBackend):
    name = "tesseract"

    def __init__(self, *, tile: int = 1600, overlap: int = 160, min_score: float = 0.5, binary: str = "tesseract"):
        super().__init__(tile=tile, overlap=overlap, min_score=min_score)
        self.binary = binary

    def _read(self, rgb: np.ndarray) -> list[TextBox]:
        exe = shutil.which(self.binary)
        if exe is None:
            raise MissingDependencyError("tesseract", "the tesseract OCR backend",
                                         "apt-get install tesseract-ocr (or use --ocr rapidocr)")
        from ..imageio import save_png

        with tempfile.TemporaryDirectory() as tmp:
            png = Path(tmp) / "tile.png"
            save_png(png, rgb)
            out = subprocess.run([exe, str(png), "stdout", "--psm", "11", "tsv"], capture_output=True, text=True)
        if out.returncode != 0:
            raise MissingDependencyError("tesseract", f"tesseract failed ({out.stderr.strip()[:200]})")
        return parse_tsv(out.stdout)


def parse_tsv(tsv: str) -> list[TextBox]:
    """Words of tesseract's TSV joined into lines (block, paragraph, line)."""
    lines: dict = {}
    for row in tsv.splitlines()[1:]:
        cols = row.split("\t")
        if len(cols) < 12 or not cols[11].strip() or float(cols[10]) < 0:
            continue
        key = tuple(cols[1:5])
        x, y, w, h = map(int, cols[6:10])
        lines.setdefault(key, []).append((cols[11], x, y, w, h, float(cols[10]) / 100))
    boxes = []
    for words in lines.values():
        x0 = min(w[1] for w in words)
        y0 = min(w[2] for w in words)
        x1 = max(w[1] + w[3] for w in words)
        y1 = max(w[2] + w[4] for w in words)
        text = " ".join(w[0] for w in words)
        score = float(np.mean([w[5] for w in words]))
        boxes.append(TextBox(text, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), score))
    return boxes
