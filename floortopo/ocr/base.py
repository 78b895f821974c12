"""The OCR backend interface, tiling of large plans, and the text box type."""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np

from ..raster import tile_spans


@dataclass(frozen=True)
class TextBox:
    """One line of text found on a plan; ``quad`` is its four corners in image pixels."""

    text: str
    quad: tuple  # ((x, y), ...) four corners
    score: float

    @property
    def centre(self) -> tuple[float, float]:
        q = np.asarray(self.quad, float)
        return float(q[:, 0].mean()), float(q[:, 1].mean())

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        q = np.asarray(self.quad, float)
        return float(q[:, 0].min()), float(q[:, 1].min()), float(q[:, 0].max()), float(q[:, 1].max())

    def to_dict(self) -> dict:
        return {"text": self.text, "quad": [list(map(float, p)) for p in self.quad], "score": round(self.score, 4)}


class OcrBackend:
    """Base class: subclasses implement ``_read(rgb) -> list[TextBox]`` on one tile.

    ``read`` tiles plans larger than ``tile`` px with ``overlap`` so small text keeps its size
    in pixels, and drops duplicates found twice in overlapping tiles.
    """

    name = "base"
    #: the shortest side a sheet of re-read regions gets (RapidOCR's detector scales a shorter side up to 736)
    min_sheet = 736

    def __init__(self, *, tile: int = 1600, overlap: int = 160, min_score: float = 0.5):
        self.tile = tile
        self.overlap = overlap
        self.min_score = min_score

    @classmethod
    def param_names(cls) -> list[str]:
        names = []
        for klass in cls.__mro__:
            if "__init__" in vars(klass):
                sig = inspect.signature(klass.__init__)
                names += [p.name for p in sig.parameters.values() if p.kind == p.KEYWORD_ONLY and p.name not in names]
        return names

    def read(self, image) -> list[TextBox]:
        from ..imageio import load_image

        rgb = load_image(image)
        h, w = rgb.shape[:2]
        boxes, cut = [], []
        # tiles of one size spread evenly: a thin leftover strip would be stretched by the detector
        for y0, th in tile_spans(h, self.tile, self.overlap):
            for x0, tw in tile_spans(w, self.tile, self.overlap):
                tile = rgb[y0:y0 + th, x0:x0 + tw]
                inner = (x0 > 0, y0 > 0, x0 + tw < w, y0 + th < h)  # tile edges another tile reads past
                for b in self._read(np.ascontiguousarray(tile)):
                    if b.score >= self.min_score and b.text.strip():
                        cut.append(_at_edge(b.bounds, tw, th, inner))
                        quad = tuple((float(x) + x0, float(y) + y0) for x, y in b.quad)
                        boxes.append(TextBox(b.text.strip(), quad, b.score))
        return _drop_duplicates(boxes, cut)

    def _read(self, rgb: np.ndarray) -> list[TextBox]:
        raise NotImplementedError

    def read_region(self, rgb: np.ndarray, box, *, scale: float = 2.0) -> list[TextBox]:
        """Read one region again, enlarged ``scale`` times (small labels the whole-plan pass missed);
        boxes come back in plan coordinates."""
        import cv2

        x0, y0, x1, y1 = (int(round(v)) for v in box)
        h, w = rgb.shape[:2]
        x0, y0, x1, y1 = max(0, x0), max(0, y0), min(w, x1), min(h, y1)
        if x1 - x0 < 8 or y1 - y0 < 8:
            return []
        crop = cv2.resize(np.ascontiguousarray(rgb[y0:y1, x0:x1]), None, fx=scale, fy=scale,
                          interpolation=cv2.INTER_CUBIC)
        out = []
        for b in self._read(crop):
            if b.score >= self.min_score and b.text.strip():
                quad = tuple((x / scale + x0, y / scale + y0) for x, y in b.quad)
                out.append(TextBox(b.text.strip(), quad, b.score))
        return out


    def read_regions(self, rgb: np.ndarray, boxes, *, scale: float = 2.0, gap: int = 24) -> list[TextBox]:
        """:meth:`read_region` for many regions in one pass: the enlarged crops are laid out in rows
        on one white sheet, read at once (text detection costs about the same for a small crop as
        for a page, so one sheet is many times faster than a read per crop), and each box found is
        taken back to the crop it lies in."""
        import cv2

        h, w = rgb.shape[:2]
        crops = []
        for box in boxes:
            x0, y0, x1, y1 = (int(round(v)) for v in box)
            x0, y0, x1, y1 = max(0, x0), max(0, y0), min(w, x1), min(h, y1)
            if x1 - x0 >= 8 and y1 - y0 >= 8:
                crops.append(((x0, y0), cv2.resize(np.ascontiguousarray(rgb[y0:y1, x0:x1]), None, fx=scale, fy=scale,
                                                   interpolation=cv2.INTER_CUBIC)))
        if not crops:
            return []
        # a sheet as wide as the widest crop or a square holding them all, whichever is wider
        area = sum(c.shape[0] * c.shape[1] for _, c in crops) * 1.5
        width = max(self.min_sheet, max(c.shape[1] for _, c in crops) + 2 * gap, int(area ** 0.5))
        places, x, y, row = [], gap, gap, 0  # shelf packing, row by row
        for origin, crop in crops:
            ch, cw = crop.shape[:2]
            if x + cw + gap > width:
                x, y, row = gap, y + row + gap, 0
            places.append((x, y, origin, crop))
            x, row = x + cw + gap, max(row, ch)
        # no side under min_sheet: the text detector scales a short side up to its own minimum,
        # and a long thin sheet grows many times over (a 1600 x 250 sheet took 2.2 s, 736 x 736 0.5 s)
        sheet = np.full((max(self.min_sheet, y + row + gap), width, 3), 255, np.uint8)
        for px, py, _, crop in places:
            sheet[py:py + crop.shape[0], px:px + crop.shape[1]] = crop
        out = []
        for b in self.read(sheet):
            cx, cy = b.centre
            for px, py, (ox, oy), crop in places:
                if px <= cx < px + crop.shape[1] and py <= cy < py + crop.shape[0]:
                    quad = tuple(((qx - px) / scale + ox, (qy - py) / scale + oy) for qx, qy in b.quad)
                    out.append(TextBox(b.text, quad, b.score))
                    break
        return out


def merge_texts(first: list, more: list) -> list:
    """``first`` plus the boxes of ``more`` not already there: a box is read again when it covers
    one of ``first`` almost wholly, or partly with a like text. (A name re-read enlarged often
    overlaps the dimension line under it; that does not make it a duplicate.)"""
    import difflib

    def same(b, k):
        o = _overlap(b.bounds, k.bounds)
        if o <= 0.3 or o > 0.7:
            return o > 0.7
        norm = lambda t: t.lower().replace(" ", "")  # noqa: E731
        return difflib.SequenceMatcher(None, norm(b.text), norm(k.text)).ratio() > 0.5

    return first + [b for b in more if not any(same(b, k) for k in first)]


def _drop_duplicates(boxes: list[TextBox], cut: list[bool] | None = None) -> list[TextBox]:
    """The same text read in two overlapping tiles: keep the higher-scoring box, but a box that
    ``cut`` says a tile's edge cuts off only where no whole one lies over it (the fragment "UR" of
    "SEJOUR" is often read surer than the word)."""
    cut = cut or [False] * len(boxes)
    kept: list[TextBox] = []
    for b, _ in sorted(zip(boxes, cut), key=lambda bc: (bc[1], -bc[0].score)):
        if not any(_overlap(b.bounds, k.bounds) > 0.5 for k in kept):
            kept.append(b)
    return kept


def _at_edge(bounds, width: int, height: int, inner: tuple) -> bool:
    """Whether a box found in a tile ``width`` x ``height`` touches one of its edges that ``inner``
    (left, top, right, bottom) says lies inside the plan: the text may run on past it."""
    x0, y0, x1, y1 = bounds
    near = max(2.0, 0.2 * min(x1 - x0, y1 - y0))
    return (inner[0] and x0 <= near) or (inner[1] and y0 <= near) or \
        (inner[2] and x1 >= width - near) or (inner[3] and y1 >= height - near)


def _overlap(a, b) -> float:
    iw = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    ih = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    smaller = min((a[2] - a[0]) * (a[3] - a[1]), (b[2] - b[0]) * (b[3] - b[1])) or 1.0
    return iw * ih / smaller


class NoOcr(OcrBackend):
    """Reads nothing: maps without room names (and corridors found by shape alone)."""

    name = "none"

    def read(self, image) -> list[TextBox]:
        return []

    def read_region(self, rgb, box, *, scale: float = 2.0) -> list[TextBox]:
        return []
