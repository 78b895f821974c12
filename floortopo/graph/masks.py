"""Stage 1: from a class map to clean wall, door and free-space masks (the paper's dilation/erosion)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..classes import DOOR, WALL, WINDOW
from ..errors import InvalidImageError
from ..raster import Parts, label_parts, ridge_width


@dataclass(frozen=True)
class Masks:
    wall: np.ndarray  # (H, W) bool
    door: np.ndarray  # (H, W) bool, doors and openings
    window: np.ndarray  # (H, W) bool, openings a segmenter called windows
    free: np.ndarray  # (H, W) bool, neither wall nor opening
    thickness: float  # measured wall thickness, px
    door_parts: Parts  # the door and window regions, labelled (find_doors takes them as they are)
    window_parts: Parts


def check_class_map(classes) -> np.ndarray:
    arr = np.asarray(classes)
    if arr.ndim != 2 or arr.size == 0:
        raise InvalidImageError(f"expected an (H, W) class map, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.integer) or arr.min() < 0 or arr.max() > WINDOW:
        raise InvalidImageError(f"class map values must be integers 0..{WINDOW}, got {arr.dtype} in "
                                f"[{arr.min()}, {arr.max()}]")
    return arr


#: the graph stages size their rules by the thinner walls of a plan: the lower quartile of the
#: stroke widths, by length drawn. With thick outer walls round thin partitions (a CVC-FP scan: 8
#: px inside, 40 px outside) the median is the outer walls', and rules sized by it drop the inner
#: doors as specks and the closets as too small (fitted on CVC-FP's training families and the
#: varied style's tuning seed 5000; the presets' uniform walls give the same either way)
THICKNESS_QUANTILE = 0.25


def wall_thickness(wall: np.ndarray) -> float:
    """The walls' stroke width the graph stages size their rules by (twice the distance-transform
    ridge at :data:`THICKNESS_QUANTILE`), at least 1 px."""
    width = ridge_width(wall, THICKNESS_QUANTILE)
    return max(1.0, width) if width is not None else 1.0


def denoise(classes, *, close_fraction: float = 1.0, min_door_fraction: float = 1.0) -> Masks:
    """Seal hairline cracks in walls and drop door specks, with sizes relative to the wall thickness.

    Parameters
    ----------
    classes : (H, W) ndarray of int — 0 background, 1 wall, 2 door, 3 window
    close_fraction : float
        Closing kernel for the barrier (wall and openings), as a fraction of the wall thickness.
    min_door_fraction : float
        Door regions smaller than ``(min_door_fraction * thickness) ** 2`` px are dropped.
    """
    import cv2

    classes = check_class_map(classes)
    wall = classes == WALL
    door = classes == DOOR
    window = classes == WINDOW
    t = wall_thickness(wall)
    k = max(1, int(round(t * close_fraction))) | 1
    barrier = wall | door | window
    sealed = cv2.morphologyEx(barrier.astype(np.uint8), cv2.MORPH_CLOSE, np.ones((k, k), np.uint8)) > 0
    wall = wall | (sealed & ~barrier)
    # a door is at least as wide as the wall is thick: smaller pieces are specks, unless long (a
    # cupboard's door in a thin partition); a speck was barrier, so it seals rather than leaks
    min_area = (min_door_fraction * t) ** 2
    door_parts = label_parts(door, min_area, min_length=t)
    window_parts = label_parts(window, min_area, min_length=t)
    kept_door, kept_window = door_parts.labels > 0, window_parts.labels > 0
    wall = wall | (door & ~kept_door) | (window & ~kept_window)
    door, window = kept_door, kept_window
    free = ~(wall | door | window)
    return Masks(wall, door, window, free, t, door_parts, window_parts)


