"""Small label-image helpers shared by the segmenters and the graph stages."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Parts:
    """The 8-connected pieces of a mask, numbered 1..n in OpenCV's scan order, with their
    ``cv2.connectedComponentsWithStats`` rows (row 0, the background's, is not kept up to date)."""

    labels: np.ndarray  # (H, W) int32, 0 = not in the mask
    stats: np.ndarray  # (n + 1, 5): x, y, w, h, area
    centroids: np.ndarray  # (n + 1, 2): x, y

    @property
    def count(self) -> int:
        return len(self.stats) - 1


def label_parts(mask: np.ndarray, min_area: float = 0.0, min_length: float | None = None) -> Parts:
    """The 8-connected pieces of ``mask`` of at least ``min_area`` pixels (or, given ``min_length``,
    whose box is at least that long); the others are dropped and the rest numbered as a labelling
    of the mask without them would number them."""
    import cv2

    n, labels, stats, cents = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    keep = stats[:, cv2.CC_STAT_AREA] >= min_area
    if min_length is not None:
        keep |= np.maximum(stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]) >= min_length
    keep[0] = True
    if keep.all():
        return Parts(labels, stats, cents)
    new_ids = np.zeros(n, np.int32)
    new_ids[keep] = np.arange(keep.sum())
    return Parts(new_ids[labels], stats[keep], cents[keep])


def drop_small(mask: np.ndarray, min_area: float) -> np.ndarray:
    """``mask`` without its 8-connected pieces smaller than ``min_area`` pixels."""
    return label_parts(mask, min_area).labels > 0


def fill_small_holes(mask: np.ndarray, max_area: float) -> np.ndarray:
    """``mask`` with its holes (4-connected pieces of the rest) of at most ``max_area`` pixels filled;
    what skimage's remove_small_holes does, in OpenCV's several times faster labelling."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats((~mask).astype(np.uint8), connectivity=4)
    fill = stats[:, cv2.CC_STAT_AREA] <= max_area
    fill[0] = False  # label 0: the mask itself
    return mask | fill[labels]


def has_holes(mask: np.ndarray) -> bool:
    """Whether some 4-connected piece of the rest lies inside ``mask``, touching no border."""
    import cv2

    # contours see the mask 8-connected and the rest 4-connected: a hole is an inner contour
    _, hierarchy = cv2.findContours(np.asarray(mask, np.uint8), cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE)
    return hierarchy is not None and bool((hierarchy[0, :, 3] >= 0).any())


def ridge_width(mask: np.ndarray, quantile: float = 0.5) -> float | None:
    """Twice the ``quantile`` (default the median) of ``mask``'s distance-transform ridge: its typical
    stroke width, px (None when it has no ridge, as an empty mask). The ridge runs along each stroke,
    so every width counts by the length drawn at it."""
    return ridge_widths(mask, (quantile,))[0]


def ridge_widths(mask: np.ndarray, quantiles) -> tuple:
    """:func:`ridge_width` at each of ``quantiles``, from one distance transform."""
    import cv2

    mask = np.asarray(mask, np.uint8)
    if mask.size and mask.all():  # no background to measure to (an all-black plan read as wall)
        return (float(min(mask.shape)),) * len(quantiles)
    dist = cv2.distanceTransform(mask, cv2.DIST_L2, 5)
    ridge = dist[(dist > 0) & (dist >= cv2.dilate(dist, np.ones((3, 3), np.uint8)) - 1e-3)]
    if not ridge.size:
        return (None,) * len(quantiles)
    return tuple(float(2 * np.quantile(ridge, q)) for q in quantiles)


#: of a sheet's longer side: groups of drawing this far apart are plans of their own (drawn side by
#: side on one sheet), each holding at least SHEET_SHARE of the largest group's (a title or a legend
#: does not count)
SHEET_GAP = 0.04
SHEET_SHARE = 0.25
#: ...and the gap that parts buildings for their footprints: floors drawn this far apart, closer
#: than SHEET_GAP (an estate agent's ground and first floor a metre apart), are buildings of their own, or
#: the gap closing makes the strip between them a space that joins the floors through their windows.
#: Tuning sets (auto's maps): R3D train room FP 208 -> 201, door FP 274 -> 253 for 1 room and 3 doors
#: fewer; CVC-FP's training families room FP 133 -> 130, door FP 178 -> 162, one door more; synthetic
#: tuning plans the same (0.03: R3D train only part of that, CVC-FP none)
FOOTPRINT_GAP = 0.015


def sheet_groups(mask: np.ndarray, gap: float = SHEET_GAP) -> tuple[np.ndarray, list]:
    """``(labels, plans)``: ``mask`` (a small copy of a sheet's drawing) in groups ``gap`` (of its
    longer side) apart, and the labels of those that are plans; ``plans`` is empty for a sheet of
    one plan."""
    import cv2

    mask = np.asarray(mask, np.uint8)
    k = max(3, int(gap * max(mask.shape))) | 1
    n, labels = cv2.connectedComponents(cv2.dilate(mask, np.ones((k, k), np.uint8)), connectivity=8)
    if n < 3:  # one group or none
        return labels, []
    weight = np.bincount(labels.ravel(), weights=mask.ravel(), minlength=n)
    plans = [g for g in range(1, n) if weight[g] >= SHEET_SHARE * weight[1:].max()]
    return labels, plans if len(plans) > 1 else []


def shrunk(mask: np.ndarray, scale: float) -> np.ndarray:
    """``mask`` brought down by ``scale`` (fx = fy) by area averages of 0/255, a cell set where any of
    it is: a one-pixel line, which nearest pixels would mostly skip, stays (uint8, not float: a 42 MP
    scan's mask is 42 MB so, 168 MB as float)."""
    import cv2

    return cv2.resize(np.asarray(mask).astype(np.uint8) * np.uint8(255), None, fx=scale, fy=scale,
                      interpolation=cv2.INTER_AREA) > 0


def framed(image: np.ndarray, width: int = 1) -> np.ndarray:
    """``image`` inside a frame of zeros ``width`` px wide: ``np.pad``'s answer, in a fraction of its
    time (it costs tens of microseconds a call, and the graph stages frame every region)."""
    h, w = image.shape[:2]
    out = np.zeros((h + 2 * width, w + 2 * width) + image.shape[2:], image.dtype)
    out[width:width + h, width:width + w] = image
    return out


def border_labels(labels: np.ndarray, n: int) -> np.ndarray:
    """(n,) bool: which labels touch the image border."""
    touches = np.zeros(n, bool)
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        touches[np.unique(edge)] = True
    return touches


def dark_ink(rgb: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels darker than Otsu's threshold of the plan's grey levels (lines and text)."""
    import cv2

    gray = cv2.cvtColor(np.ascontiguousarray(rgb[..., :3]), cv2.COLOR_RGB2GRAY)
    _, dark = cv2.threshold(gray, 0, 1, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    return dark.astype(bool)


def inside_polygon(ink: np.ndarray, polygon, *, margin: int = 3) -> np.ndarray:
    """``ink`` cropped to a polygon's box with everything outside the polygon, or within ``margin``
    px of its edge (the walls round a room), cleared."""
    import cv2

    poly = np.asarray(polygon, np.int32)
    x, y, w, h = cv2.boundingRect(poly)
    inside = np.zeros((h, w), np.uint8)
    cv2.fillPoly(inside, [poly - [x, y]], 1)
    if margin:
        inside = cv2.erode(inside, np.ones((2 * margin + 1,) * 2, np.uint8))
    return ink[y:y + h, x:x + w] & (inside > 0)


def tile_spans(n: int, t: int, overlap: int) -> list[tuple[int, int]]:
    """(start, length) of the tiles along one axis of ``n`` px: as few tiles of at most ``t`` px as
    cover it with ``overlap`` px shared between neighbours, all of one length, spread evenly (a plan
    a little wider than a tile costs two half-tiles, not two whole ones)."""
    if n <= t:
        return [(0, n)]
    overlap = min(overlap, t // 2)
    k = -(-(n - overlap) // (t - overlap))
    length = min(t, -(-(n + (k - 1) * overlap) // k))
    return [(round(i * (n - length) / (k - 1)), length) for i in range(k)]
