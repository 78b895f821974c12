"""Doors drawn as a swing arc on an unbroken wall line (CAD plans often draw the wall through a door
and only the leaf and its arc say where it is): a class map whose walls run on through such a door
gets the door marked where the arc's quarter circle meets the wall.

A stroke is taken for a door's swing when, off the walls, it is a quarter circle (with or without the
open leaf) centred on a wall's face at a corner of its box; the wall runs along the box's side through
that corner and on through the whole swing (not only at the jambs of a door marked thin already, as on
real-dev's cubi3 balcony), the side across the wall, where the leaf stands open, has none (a shower
tray in a room's corner has a wall on both sides), no leaf lies along the wall, and no wall's end lies
at the leaf's tip (that is a door drawn in a gap across the leaf's side: its arc is the same quarter
circle). It must be as wide as the plan's doors marked already, and no door be marked beside it (the
arc of a door drawn in its gap). Chosen on tuning plans only: see :mod:`~floortopo.segment.auto`."""

from __future__ import annotations

import numpy as np

from ..errors import InvalidImageError

#: a pixel is a stroke where it is this much darker than the paper or fill under it (thin grey arcs too)
STROKE_LEVEL = 210
#: an arc's radius against the median door marked already, and at least this many px: below it a toilet
#: bowl or a sink against a wall is as round as a door's swing at this resolution (R3D train: 20 of 22
#: arcs found under 24 px were fixtures)
RADIUS_RANGE = (0.5, 1.8)
MIN_RADIUS = 24
#: how near the quarter circle a stroke's pixels lie (px), the share of them (leaf aside) that must, and
#: the share of the quarter circle that must have ink near it
TOLERANCE = 3.0
ARC_SHARE = 0.65
ARC_COVER = 0.9
#: where no door is marked to size them by, arcs up to this fraction of the plan's shorter side count
NO_DOORS_SIDE = 10


def mark_swing_doors(classes: np.ndarray, rgb: np.ndarray) -> np.ndarray:
    """``classes`` (0 background, 1 wall, 2 door, 3 window) with the doors of ``rgb``'s swing arcs that
    lie on unbroken walls marked (a copy; ``classes`` itself where there are none). Doors are sized by
    those marked already; where none is, any arc from :data:`MIN_RADIUS` to a :data:`NO_DOORS_SIDE`-th
    of the plan's shorter side counts (varied seed 6000's 64 truth masks with every door made wall: 313
    of 321 marks at a door, 131 of 169 doors drawn on the wall line back; R3D train's 90 auto maps so:
    11 of 22, CVC-FP's 29: 13 of 16)."""
    import cv2

    from ..imageio import flattened

    if not isinstance(classes, np.ndarray) or not isinstance(rgb, np.ndarray) or classes.ndim != 2 \
            or rgb.ndim != 3 or rgb.shape[:2] != classes.shape or rgb.dtype != np.uint8:
        got = f"{np.shape(classes)} and {getattr(rgb, 'dtype', type(rgb).__name__)} {np.shape(rgb)}"
        raise InvalidImageError(f"mark_swing_doors expects an (H, W) class map and the (H, W, 3) uint8 plan it "
                                f"came from; got {got}")
    door = (classes == 2).astype(np.uint8)
    door_stats = cv2.connectedComponentsWithStats(door, connectivity=8)[2][1:]  # (labels not kept: memory)
    lengths = door_stats[:, 2:4].max(1)[door_stats[:, 4] >= 4]
    if len(lengths):
        typical = float(np.median(lengths))
        lo, hi = max(RADIUS_RANGE[0] * typical, MIN_RADIUS), RADIUS_RANGE[1] * typical
    else:  # no door marked at all (every door drawn on the wall line): any arc a door could be
        typical = 0.0
        lo, hi = MIN_RADIUS, min(classes.shape) / NO_DOORS_SIDE
    walls = classes == 1
    near_wall = cv2.dilate(walls.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    strokes = (flattened(rgb) < STROKE_LEVEL) & ~near_wall & (classes != 2)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(strokes.astype(np.uint8), connectivity=8)
    side, short = stats[:, 2:4].max(1), stats[:, 2:4].min(1)
    # a quarter circle's box is square-ish, as wide as a door, and mostly empty
    candidates = np.nonzero((side >= lo) & (side <= hi) & (short >= 0.6 * side) &
                            (stats[:, 4] <= 0.35 * stats[:, 2] * stats[:, 3]))[0]
    out = classes
    for i in candidates[candidates > 0]:
        span = _door_span(labels, walls, stats[i], i)
        if span is None or _door_beside(door_stats, stats[i], typical):
            continue
        if out is classes:
            out = classes.copy()
        window, mark = span
        out[window][mark] = 2
    return out


def _door_span(labels, walls, stat, label):
    """For one stroke: (window slices, mask of the wall pixels to mark there) where it is a
    swing arc on a wall, else None. Each of the box's corners is tried as the hinge with each of its
    two sides as the wall, by turning the window so that the wall lies left and the hinge top left."""
    x, y, bw, bh, _ = stat
    r = float(max(bw, bh))
    m = int(np.ceil(0.8 * r))  # room round the box for the wall (a wall is thinner than a door is wide)
    h, w = walls.shape
    y0, y1, x0, x1 = max(0, y - m), min(h, y + bh + m), max(0, x - m), min(w, x + bw + m)
    window = (slice(y0, y1), slice(x0, x1))
    comp, wall = labels[window] == label, walls[window]
    box = (y - y0, x - x0, y - y0 + bh, x - x0 + bw)  # top, left, bottom, right in the window
    for k in range(4):
        for flip in (False, True):
            t, l, b, rr = _turned_box(box, comp.shape, k, flip)
            mark = _wall_at_left(_turned(comp, k, flip), _turned(wall, k, flip), t, l, b, rr, r)
            if mark is not None:
                return window, _unturned(mark, k, flip)
    return None


def _wall_at_left(comp, wall, t, l, b, r_, radius):
    """In a window turned so the wall would lie left of the box (rows t..b, columns l..r_) and the hinge
    at its top left: the mask of wall pixels to mark, or None where this is no swing arc on a wall."""
    import cv2

    if b - t < 0.6 * radius or l < 6 or t < 6:
        return None
    rows = wall[t:b, l - 6:l].any(1)
    if rows.mean() < 0.8:  # the wall runs along the box's left side
        return None
    if wall[t - 6:t, l:r_].any(0).mean() > 0.5:  # the leaf's side is open
        return None
    # the hinge lies on the wall's face, a few px left of the box (strokes that near a wall were dropped)
    face = next(g for g in range(1, 7) if wall[t:b, l - g].mean() >= 0.5 or g == 6)
    h = l - face + 1
    radius = float(max(r_ - h, b - t))
    ys, xs = np.nonzero(comp[t:b, h:r_])
    d = np.hypot(xs, ys)
    tol = TOLERANCE + 0.04 * radius
    on_arc = np.abs(d - radius) <= tol
    leaf = ys <= tol
    if (on_arc & ~leaf).sum() < ARC_SHARE * max(1, (~leaf).sum()):
        return None
    if len(np.unique(ys[xs <= face + tol])) > 0.4 * radius:  # a leaf stands across the wall, not along it
        return None
    # the leaf's tip swings out into the room: a wall's end there is the far jamb of a door drawn in a
    # gap across the leaf's side (its arc is the same quarter circle)
    reach = int(tol) + 6
    tip_x = int(h + radius)
    if wall[max(0, t - reach):t + reach, max(0, tip_x - reach):tip_x + reach].any():
        return None
    k = 2 * int(TOLERANCE) + 1
    near = cv2.dilate(comp[t:b, h:r_].astype(np.uint8), np.ones((k, k), np.uint8)).astype(bool)
    a = np.radians(np.arange(0, 91, 3))
    py = np.minimum(np.round(radius * np.sin(a)).astype(int), near.shape[0] - 1)
    px = np.minimum(np.round(radius * np.cos(a)).astype(int), near.shape[1] - 1)
    kept = px >= face  # the arc's end at the wall was dropped with the strokes near it
    if near[py[kept], px[kept]].mean() < ARC_COVER:
        return None
    mark = np.zeros_like(wall)
    for row in range(t, b):  # each row's run of wall next to the box (the wall face lies a few px off)
        col = l - 1
        while col >= 0 and l - col <= 4 and not wall[row, col]:
            col -= 1
        while col >= 0 and wall[row, col]:
            mark[row, col] = True
            col -= 1
    # the wall runs on through the whole swing (not only the jambs of a door marked thin already)
    return mark if mark[t:b].any(1).mean() >= 0.8 else None


def _door_beside(door_stats, stroke, typical) -> bool:
    """Whether a door marked already (not a sliver) touches the stroke's box: the arc is that door's,
    drawn in its gap (a door marked beside the box, as at a corridor's corner, is another door)."""
    sx, sy, sw, sh, _ = stroke
    e = 6
    x, y, w, h, area = door_stats.T
    near = (x < sx + sw + e) & (x + w > sx - e) & (y < sy + sh + e) & (y + h > sy - e)
    return bool((near & (area >= 0.15 * typical * typical)).any())


def _turned(a, k, flip):
    a = np.rot90(a, k)
    return a[:, ::-1] if flip else a


def _unturned(a, k, flip):
    a = a[:, ::-1] if flip else a
    return np.rot90(a, -k)


def _turned_box(box, shape, k, flip):
    """The box (top, left, bottom, right) of an array of ``shape`` after _turned."""
    t, l, b, r = box
    h, w = shape
    for _ in range(k % 4):  # np.rot90 once: (row, col) -> (w - 1 - col, row)
        t, l, b, r = w - r, t, w - l, b
        h, w = w, h
    if flip:
        l, r = w - r, w - l
    return t, l, b, r
