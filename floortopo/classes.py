"""Segmentation class indices shared by every segmenter, dataset and metric."""

from __future__ import annotations

import numpy as np

BACKGROUND = 0
WALL = 1
DOOR = 2  #: a door, or the paper's "opening" class (doors and windows together)
WINDOW = 3  #: kept apart by synthetic plans and CubiCasa5K; merged into DOOR for the paper's metrics

CLASS_NAMES = ("background", "wall", "door", "window")
PAPER_CLASS_NAMES = ("background", "wall", "door")

#: RGB colours used to render class masks for people
CLASS_COLOURS = np.array([[255, 255, 255], [40, 40, 40], [220, 40, 40], [40, 120, 230]], np.uint8)


def to_paper_classes(mask: np.ndarray) -> np.ndarray:
    """Map a 4-class mask to the paper's 3 classes: windows join openings, as R3D labels them."""
    out = np.asarray(mask).copy()
    out[out == WINDOW] = DOOR
    return out


def colourise(mask: np.ndarray) -> np.ndarray:
    """(H, W) class mask → (H, W, 3) uint8 RGB picture."""
    return CLASS_COLOURS[np.clip(np.asarray(mask), 0, len(CLASS_COLOURS) - 1)]
