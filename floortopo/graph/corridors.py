"""Stage 4: which spaces are corridors — text (the paper's rule) and shape together."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .semantic import is_corridor_name, text_role


@dataclass(frozen=True)
class Shape:
    width: float  # typical width, px (twice the median distance-transform ridge)
    elongation: float  # length / width, with length = area / width


def region_shape(region_mask: np.ndarray) -> Shape:
    import cv2

    m = region_mask.astype(np.uint8)
    area = float(m.sum())
    if area == 0:
        return Shape(0.0, 0.0)
    dist = cv2.distanceTransform(np.pad(m, 1), cv2.DIST_L2, 5)
    ridge = dist[(dist > 0) & (dist >= cv2.dilate(dist, np.ones((3, 3), np.uint8)) - 1e-3)]
    width = float(2 * np.median(ridge)) if ridge.size else 1.0
    return Shape(width, area / width / width)


def is_corridor(name: str | None, shape: Shape, doors: int, *, min_elongation: float = 4.0,
                min_doors: int = 3) -> bool:
    """A named corridor ("Corridor 2600", "Hall") is one; another name (not just a room number)
    makes a room; an unnamed space is a corridor when it is long and thin and serves several doors.
    """
    if is_corridor_name(name):
        return True
    if name and text_role(name) == "name":
        return False
    long_and_thin = shape.elongation >= min_elongation and doors >= min_doors
    busy = shape.elongation >= min_elongation * 0.6 and doors >= 2 * min_doors
    return long_and_thin or busy
