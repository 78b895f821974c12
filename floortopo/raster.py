"""Small label-image helpers shared by the segmenters and the graph stages."""

from __future__ import annotations

import numpy as np


def drop_small(mask: np.ndarray, min_area: float) -> np.ndarray:
    """``mask`` without its 8-connected pieces smaller than ``min_area`` pixels."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    keep = stats[:, cv2.CC_STAT_AREA] >= min_area
    keep[0] = False
    return keep[labels]


def fill_small_holes(mask: np.ndarray, max_area: float) -> np.ndarray:
    """``mask`` with its holes (4-connected pieces of the rest) of at most ``max_area`` pixels filled;
    what skimage's remove_small_holes does, in OpenCV's several times faster labelling."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats((~mask).astype(np.uint8), connectivity=4)
    fill = stats[:, cv2.CC_STAT_AREA] <= max_area
    fill[0] = False  # label 0: the mask itself
    return mask | fill[labels]


def border_labels(labels: np.ndarray, n: int) -> np.ndarray:
    """(n,) bool: which labels touch the image border."""
    touches = np.zeros(n, bool)
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        touches[np.unique(edge)] = True
    return touches
