"""Stairs read off the drawing: a room whose floor shows a flight of treads, five or more parallel
lines evenly spaced, is stairs whatever its label says (or where it has none)."""

from __future__ import annotations

import numpy as np

MIN_TREADS = 5
REGULAR = 0.3  # tread spacings within this share of their median count as one flight


def has_treads(ink: np.ndarray) -> bool:
    """Whether a room's interior ink (bool, walls cut away) draws a flight of treads: lines across
    the room's width or height, each spanning a quarter of it or more, at least :data:`MIN_TREADS`
    in a row at an even spacing of 4 px up to a fifth of the room."""
    import cv2

    ink = np.asarray(ink, bool)
    if ink.ndim != 2 or min(ink.shape) < 12:
        return False
    for grid in (ink, ink.T):
        run = max(3, int(0.25 * grid.shape[0]))  # an unbroken stroke down the column, not text or dashes
        strokes = cv2.erode(grid.astype(np.uint8), np.ones((run, 1), np.uint8), borderType=cv2.BORDER_CONSTANT,
                            borderValue=0)
        if _flight(strokes.any(axis=0), grid.shape[1]):
            return True
    return False


def _flight(is_line: np.ndarray, extent: int) -> bool:
    """Whether the columns marked as lines hold MIN_TREADS or more evenly spaced line centres."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], is_line.astype(np.int8), [0]])))
    starts, ends = edges[::2], edges[1::2]
    centres = (starts + ends - 1) / 2.0
    thin = (ends - starts) <= 4  # treads are strokes, not filled bands
    centres = centres[thin]
    if len(centres) < MIN_TREADS:
        return False
    gaps = np.diff(centres)
    best = run = 1
    for a, b in zip(gaps, gaps[1:]):
        ok = 4 <= b <= 0.2 * extent and abs(b - a) <= REGULAR * max(a, b)
        run = run + 1 if ok else 1
        best = max(best, run)
    return best + 1 >= MIN_TREADS  # a run of k regular gaps joins k + 1 treads


def mark_stairs(fmap, rgb: np.ndarray) -> list[str]:
    """Give ``type: "stairs"`` to the rooms of ``fmap`` whose floor in ``rgb`` draws treads; returns
    their ids."""
    from ..raster import dark_ink, inside_polygon

    dark = dark_ink(rgb)
    found = []
    for node in fmap.nodes_of("room"):
        if len(node.get("polygon", ())) >= 3 and has_treads(inside_polygon(dark, node["polygon"])):
            node["type"] = "stairs"
            found.append(node["id"])
    return found
