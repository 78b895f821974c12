"""Plans drawn at an angle: find the rotation that makes their walls axis-aligned.

Every segmenter reads walls best along rows and columns: ``classical`` bridges door gaps along them and
the networks were trained on upright plans. A plan drawn turned (a site-oriented plan, a sheet laid out
at 25 degrees) is segmented turned upright and its class map turned back (:func:`segment_upright`).
Small skews (up to :data:`SMALL_SKEW`) are left to the segmenters; ``classical`` straightens those itself.
"""

from __future__ import annotations

import numpy as np

#: degrees; a plan whose walls are this close to axis-aligned is segmented as it is
SMALL_SKEW = 3.0
#: a turn beyond SMALL_SKEW is taken only when it makes the ink's row and column profiles this much more
#: peaked than the best near-upright angle does. Turned 10-44 degrees, synthetic plans of the tuning
#: seeds (every wall family, both presets) score 1.46-3.04, the real estate-agent plan turned 25 degrees
#: in real-dev's cubicasa-style multi.jpg 2.1; upright plans at most 1.13 (R3D train, CVC-FP, real-dev,
#: the tuning seeds; CMU Gates, 4 degrees off, 1.11). Checked once on held-out sets: R3D test's round
#: plan 62.jpg 1.22, nothing else above 1.06, so no held-out plan is turned. Of 408 plans of every set,
#: 24 are sheets of several parts (plan_parts) and only real-dev's multi.jpg has a turned one
MIN_GAIN = 1.4
_SIDE = 256  # px; the angle is searched on a copy this size, in steps of _STEP degrees, then of 0.2
_STEP = 2.0
_PAPER_NOISE = 32.0  # grey levels


def plan_angle(rgb: np.ndarray) -> float:
    """The rotation, degrees (OpenCV's sign: counter-clockwise), that makes ``rgb``'s walls
    axis-aligned, if it is more than :data:`SMALL_SKEW`; else 0."""
    return _angle(_darkness(rgb, _SIDE))


def _angle(small: np.ndarray) -> float:
    """:func:`plan_angle` of a plan's :func:`_darkness` copy."""
    coarse = {a: _peakedness(small, a) for a in np.arange(-44.0, 45.0, _STEP)}
    near = max(v for a, v in coarse.items() if abs(a) <= SMALL_SKEW)
    far = max((a for a in coarse if abs(a) > SMALL_SKEW), key=coarse.get)
    if near <= 0 or coarse[far] < MIN_GAIN * near:
        return 0.0
    fine = {a: _peakedness(small, a) for a in np.arange(far - _STEP, far + _STEP + 1e-9, 0.2)}
    return round(float(max(fine, key=fine.get)), 1)


def _darkness(rgb: np.ndarray, size: int) -> np.ndarray:
    """A copy of the plan's ink weight (darker than the paper, 0-1), its longer side at most ``size``,
    on a square canvas big enough to turn it any way without cutting its corners."""
    import cv2

    scale = min(1.0, size / max(rgb.shape[:2]))
    small = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    lum = cv2.cvtColor(small, cv2.COLOR_RGB2GRAY).astype(np.float32)
    # clearly darker than the paper: a paper tint, a scan's shading or a margin of another grey weighs nothing
    dark = np.clip(np.percentile(lum, 90) - lum - _PAPER_NOISE, 0, None) / 255.0
    h, w = dark.shape
    side = int(np.ceil(np.hypot(h, w))) + 2
    canvas = np.zeros((side, side), np.float32)
    y0, x0 = (side - h) // 2, (side - w) // 2
    canvas[y0:y0 + h, x0:x0 + w] = dark
    return canvas


def _peakedness(dark: np.ndarray, angle: float) -> float:
    """How much the ink, turned by ``angle``, piles up on a few rows and columns (walls do)."""
    import cv2

    side = dark.shape[0]
    m = cv2.getRotationMatrix2D((side / 2, side / 2), float(angle), 1.0)
    turned = cv2.warpAffine(dark, m, (side, side), flags=cv2.INTER_LINEAR)
    return float((turned.sum(1) ** 2).sum() + (turned.sum(0) ** 2).sum())


def segment_upright(rgb: np.ndarray, segment) -> np.ndarray:
    """``segment(rgb)``, on ``rgb`` turned upright first where :func:`plan_angle` finds it drawn at an
    angle; the class map comes back in ``rgb``'s own frame and size. On a sheet of several plans (see
    :func:`plan_parts`) each turned plan is segmented on its own, turned upright, and the rest of the
    sheet as it is."""
    small = _darkness(rgb, _SIDE)
    angle = _angle(small)
    if angle != 0.0:
        return _segment_turned(rgb, segment, angle)
    parts = plan_parts(rgb, small)
    paper = _paper(rgb) if parts else None
    turned = []
    for mask, box in parts:
        part_angle = plan_angle(_part(rgb, mask, box, paper))
        if part_angle != 0.0:
            turned.append((mask, box, part_angle))
    if not turned:
        return segment(rgb)
    sheet = rgb.copy()
    for mask, _, _ in turned:
        sheet[mask] = paper
    classes = segment(sheet)
    for mask, (x, y, w, h), part_angle in turned:
        inside = mask[y:y + h, x:x + w]
        classes[y:y + h, x:x + w][inside] = _segment_turned(_part(rgb, mask, (x, y, w, h), paper), segment,
                                                            part_angle)[inside]
    return classes


def _part(rgb: np.ndarray, mask: np.ndarray, box: tuple, paper: tuple) -> np.ndarray:
    """The crop of ``rgb`` to ``box``, paper wherever ``mask`` (one plan of a sheet) is not."""
    x, y, w, h = box
    crop = rgb[y:y + h, x:x + w].copy()
    crop[~mask[y:y + h, x:x + w]] = paper
    return crop


def plan_parts(rgb: np.ndarray, small: np.ndarray | None = None) -> list:
    """The plans drawn side by side on a sheet (see :func:`~floortopo.raster.sheet_groups`):
    ``(mask, (x, y, w, h))`` for each; [] for a sheet of one plan. ``small``: the plan's
    :func:`_darkness` copy, where the caller has it."""
    import cv2

    from ..raster import sheet_groups

    small = _darkness(rgb, _SIDE) if small is None else small
    labels, plans = sheet_groups(small > 0)
    h, w = rgb.shape[:2]
    scale = min(1.0, _SIDE / max(h, w))
    sh, sw = int(round(h * scale)), int(round(w * scale))
    y0, x0 = (small.shape[0] - sh) // 2, (small.shape[1] - sw) // 2
    parts = []
    for label in plans:
        part = (labels[y0:y0 + sh, x0:x0 + sw] == label).astype(np.uint8)
        mask = cv2.resize(part, (w, h), interpolation=cv2.INTER_NEAREST) > 0
        ys, xs = np.nonzero(mask)
        parts.append((mask, (int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1))))
    return parts


def _paper(rgb: np.ndarray) -> tuple:
    """The paper's colour: the mean of the plan's lightest tenth."""
    import cv2

    lum = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    return tuple(int(v) for v in rgb[lum >= np.percentile(lum, 90)].mean(axis=0))


def _segment_turned(rgb: np.ndarray, segment, angle: float) -> np.ndarray:
    """``segment`` on ``rgb`` turned ``angle`` degrees on a canvas that holds every corner, its class
    map turned back into ``rgb``'s frame."""
    import cv2

    h, w = rgb.shape[:2]
    side = int(np.ceil(np.hypot(h, w)))
    m = cv2.getRotationMatrix2D((w / 2, h / 2), angle, 1.0)
    m[:, 2] += ((side - w) / 2, (side - h) / 2)
    turned = cv2.warpAffine(rgb, m, (side, side), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                            borderValue=_paper(rgb))
    classes = segment(turned)
    back = cv2.invertAffineTransform(m)
    return cv2.warpAffine(classes, back, (w, h), flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT,
                          borderValue=0)
