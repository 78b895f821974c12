"""A segmenter with no weights: walls by ink thickness and length, doors and windows by wall gaps.

Steps (each a function below):
1. ``ink_mask``: dark-on-paper binarisation relative to the paper colour (tinted paper, pale room
   fills and coloured walls all work), with wall bands drawn as two outlines filled in.
2. ``wall_mask``: keep ink that is as thick as the measured wall thickness, or long and straight
   (thin-line plans of public buildings); drop text, furniture, door leaves and arcs.
3. ``bridge_gaps``: collinear wall ends facing each other across a gap of door/window size form an
   opening band as thick as the wall (wider where a door's swing is drawn beside the gap); bands
   whose inside carries thin lines parallel to the wall are windows, the rest doors (their swing
   arcs and leaves were removed with the non-walls).
   First the sliding doors drawn in the line of a wall are taken back from the wall mask:
   ``inline_leaves`` finds leaves drawn darker than the wall, ``offset_leaves`` (thin walls) leaves
   drawn like the wall, by their shape.

A plan a little off straight is rotated axis-aligned first (``skew_angle``) and the result rotated back.
"""

from __future__ import annotations

import numpy as np

from ..classes import DOOR, WALL, WINDOW
from .base import Segmenter, check_positive
from ..raster import border_labels, drop_small


#: a gap up to this many times ``max_gap`` is still a doorway where its swing is drawn beside it (an
#: arc as wide as the gap, see _swing_arc): a door drawn at 1:100 on a 300 dpi scan is some 100 px
#: wide, wider than a plain gap may be without closing open sides. Tuning plans, classical alone:
#: CVC-FP's 53 training plans rooms 30.3 -> 57.2 %, doors 16.3 -> 47.8 %, room FP 420 -> 411;
#: varied seed 5000's first 30 rooms 76.8 -> 78.6 %, doors 255 -> 263 of 453. Any ink beside the gap
#: (_swing_symbol) found more on CVC-FP (64.2 %) but bridged hairline walls the wall mask missed
SWING_GAP = 2.0


class ClassicalSegmenter(Segmenter):
    """Classical floor plan segmentation.

    Parameters
    ----------
    max_gap : float, optional
        Widest plain door or window gap to bridge, in px; default ``max(80, 9 * wall thickness)``;
        a door whose leaf and swing are drawn beside its gap may be :data:`SWING_GAP` times as wide.
    wall_thickness : float, optional
        Wall thickness in px; measured from the plan when not given.
    min_wall_length : float
        Thin ink shorter than this (px) is not a wall.
    """

    name = "classical"
    description = "Classical CV segmenter (no weights)."

    def __init__(self, *, max_gap: float | None = None, wall_thickness: float | None = None,
                 min_wall_length: float = 40.0):
        self.max_gap = max_gap
        self.wall_thickness = wall_thickness
        self.min_wall_length = min_wall_length

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        import cv2

        check_positive("ClassicalSegmenter", max_gap=self.max_gap, wall_thickness=self.wall_thickness,
                       min_wall_length=self.min_wall_length)
        ink = ink_mask(rgb)
        if ink.sum() < 20:
            return np.zeros(rgb.shape[:2], np.uint8)
        angle = skew_angle(ink)
        rgb_axis, measured = rgb, ink
        if abs(angle) > 0.05:  # work on an axis-aligned plan, so wall gaps can be bridged along rows
            ink = _rotate(ink.astype(np.uint8), angle, cv2.INTER_NEAREST) > 0
            rgb_axis = _rotate(rgb, angle, cv2.INTER_LINEAR, border=cv2.BORDER_REPLICATE)
            # measure on the rotated image's own ink: one-pixel outline lines rotated by nearest
            # pixels break up, and the fill between them (the wall's thickness) goes with them
            measured = ink_mask(rgb_axis)
        thickness = self.wall_thickness or measure_wall_thickness(measured)
        if not self.wall_thickness and thickness > HAIRLINE and hairline_walls(ink, thickness):
            thickness = HAIRLINE
        walls = wall_mask(ink, thickness, min_length=self.min_wall_length)
        max_gap = self.max_gap or max(80.0, 9 * thickness)
        three = window_bands(ink, thickness)
        two = window_bands(ink, thickness, min_runs=2) & ~three
        windows = _between_walls(three, walls & ~three, thickness) | \
            _between_walls(two, walls & ink & ~two, thickness, max_length=max_gap)
        walls &= ~windows
        # sliding doors drawn in the line of the wall, which the wall mask took for wall; two offset
        # leaves also look like a window's lines, so they take its band back
        leaves = np.zeros_like(walls)
        if thickness < 9:  # thicker walls' leaves are far thinner: the wall mask drops them, bridge_gaps finds the gap
            leaves = inline_leaves(rgb_axis, walls | windows, ink, thickness, max_gap=max_gap)
        if thickness < 6:  # in thicker walls leaves drawn like the wall are thinner, and drop out with it
            leaves |= offset_leaves(rgb_axis, walls | windows, ink, thickness, max_gap=max_gap)
        walls &= ~leaves
        leaves |= _touching(windows, leaves)
        windows &= ~leaves
        doors, gap_windows = bridge_gaps(walls | windows, ink, thickness, max_gap=max_gap,
                                         swing_gap=SWING_GAP * max_gap)
        doors |= leaves | _touching(gap_windows, leaves)
        gap_windows &= ~doors
        out = np.zeros(rgb.shape[:2], np.uint8)
        out[walls] = WALL
        out[doors] = DOOR
        out[windows | gap_windows] = WINDOW
        if abs(angle) > 0.05:
            out = _rotate(out, -angle, cv2.INTER_NEAREST)
        return out


def _rotate(img: np.ndarray, angle: float, flags, *, border: int = 0) -> np.ndarray:
    """``img`` rotated about its centre; corners outside it become 0 (or follow ``border``, an OpenCV mode)."""
    import cv2

    h, w = img.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2, h / 2), angle, 1.0)
    return cv2.warpAffine(img, m, (w, h), flags=flags, borderMode=border, borderValue=0)


def skew_angle(ink: np.ndarray, *, max_angle: float = 3.0, step: float = 0.1) -> float:
    """Rotation (degrees, OpenCV's sign) that makes the plan's long lines axis-aligned.

    Scores each candidate by how peaked the row and column ink profiles are (a projection
    profile search on a downsampled copy).
    """
    import cv2

    scale = min(1.0, 600 / max(ink.shape))
    small = cv2.resize(ink.astype(np.float32), None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    h, w = small.shape
    best, best_score = 0.0, -1.0
    for angle in np.arange(-max_angle, max_angle + 1e-9, step):
        m = cv2.getRotationMatrix2D((w / 2, h / 2), float(angle), 1.0)
        rot = cv2.warpAffine(small, m, (w, h), flags=cv2.INTER_LINEAR)
        score = float((rot.sum(1) ** 2).sum() + (rot.sum(0) ** 2).sum())
        if score > best_score:
            best, best_score = float(angle), score
    return round(best, 2)


def ink_mask(rgb: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels clearly darker than the paper (pale fills are not ink)."""
    import cv2
    from skimage.filters import apply_hysteresis_threshold

    lum = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY).astype(np.float32)
    paper = float(np.percentile(lum, 90))
    dark = paper - lum
    otsu, _ = cv2.threshold(np.clip(dark, 0, 255).astype(np.uint8), 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    level = float(np.clip(otsu, 72, 160))
    strong = dark > level
    # a blurred thin outline wall fades to a band just paler than the level: paler pixels count where
    # they join clear ink, but not as the one-pixel soft rim of clear ink (lines, text, furniture
    # grow no thicker); the weak level stays above the palest room fills
    weak = apply_hysteresis_threshold(dark, max(56.0, level - 16), level) & ~strong
    rim = cv2.dilate(strong.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool) & ~strong
    beyond = weak & ~rim
    return strong | (weak & cv2.dilate(beyond.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool))


def measure_wall_thickness(ink: np.ndarray) -> float:
    """Typical wall thickness: the thickness of the thickest long strokes, robust to text."""
    import cv2

    filled = fill_bands(ink, 12).astype(np.uint8)
    dist = cv2.distanceTransform(filled, cv2.DIST_L2, 5)
    # only long straight strokes count (walls; not text, arcs or blobs of furniture)
    long = cv2.morphologyEx(filled, cv2.MORPH_OPEN, np.ones((1, 41), np.uint8)) | \
        cv2.morphologyEx(filled, cv2.MORPH_OPEN, np.ones((41, 1), np.uint8))
    # local maxima of the distance along strokes give half-thicknesses; weight by how common
    ridge = dist[(dist >= 1) & (dist >= cv2.dilate(dist, np.ones((3, 3), np.uint8)) - 1e-3) & (long > 0)]
    if ridge.size == 0:
        return 3.0
    values = np.round(2 * ridge)
    hist = np.bincount(values.astype(int))
    hist[:3] = 0
    if hist.sum() == 0:
        return 3.0
    return float(max(3, np.argmax(hist)))  # the commonest thickness of long strokes


def fill_bands(ink: np.ndarray, max_width: float) -> np.ndarray:
    """Ink plus the paper enclosed between two close parallel lines (outline and hatched walls)."""
    import cv2

    paper = (~ink).astype(np.uint8)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(paper, connectivity=4)
    dist = cv2.distanceTransform(paper, cv2.DIST_L2, 3)
    peak = np.zeros(n, np.float32)
    np.maximum.at(peak, labels.ravel(), dist.ravel())
    narrow = (peak <= max_width / 2) & ~border_labels(labels, n)
    narrow[0] = False
    return ink | narrow[labels] | _between_lines(ink, max_width)


def _between_lines(ink: np.ndarray, max_width: float) -> np.ndarray:
    """Paper between two parallel lines at most ``max_width`` apart that run side by side for a while.

    Faint, anti-aliased outline walls have pixels too pale to be ink, so the paper between their lines
    leaks into the rooms and is not enclosed; bridging short breaks along each line, then across the
    pair, finds it all the same. Runs shorter than ``4 * max_width`` (text, symbols) do not count."""
    import cv2

    ink8 = ink.astype(np.uint8)
    # odd sizes: an even element shifts a closing by a pixel
    run = int(max(24, 4 * max_width)) | 1
    k, mend = int(max_width) | 1, run // 6 | 1
    out = np.zeros_like(ink8)
    for across, along, gaps in (((1, k), (run, 1), (mend, 1)), ((k, 1), (1, run), (1, mend))):
        mended = cv2.morphologyEx(ink8, cv2.MORPH_CLOSE, np.ones(gaps, np.uint8))  # breaks along each line
        between = cv2.morphologyEx(mended, cv2.MORPH_CLOSE, np.ones(across, np.uint8)) & ~mended & 1
        out |= cv2.morphologyEx(between, cv2.MORPH_OPEN, np.ones(along, np.uint8))
    return out.astype(bool)


def wall_mask(ink: np.ndarray, thickness: float, *, min_length: float = 40.0) -> np.ndarray:
    """Walls: band-filled ink that is at least ~wall-thick, or long straight lines, in big pieces."""
    import cv2

    filled = fill_bands(ink, max(6.0, thickness * 1.5)).astype(np.uint8)
    r = max(1, int(round(thickness * 0.3)))
    thick = cv2.morphologyEx(filled, cv2.MORPH_OPEN, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1,) * 2))
    length = int(max(min_length, 4 * thickness))
    # strokes thinner than ~0.6 of a thin-line plan's walls (door leaves, text) go
    k = max(2, int(np.ceil(thickness * 0.6)))
    if thickness < HAIRLINE:  # walls of a pixel: any opening takes them
        core = filled
    else:
        core = cv2.morphologyEx(filled, cv2.MORPH_OPEN, np.ones((k, k), np.uint8)) if thickness < 6 else thick
    lines = _long_lines(core, length)
    # thick ink counts where it joins the long-line network (junctions, curved walls), or is itself large
    # in thin-line plans only pieces as wide as the walls count (leaves and arcs are about as thin)
    body = core if thickness < 6 else thick
    walls = lines | _reconstruct(body & cv2.dilate(filled, np.ones((3, 3), np.uint8)), lines)
    return drop_small(walls.astype(bool), min_area=max(40.0, 3 * thickness * thickness))


#: the thickness a plan of hairline walls is handled at, px
HAIRLINE = 2.0
#: below this share of its long straight ink surviving the opening that drops strokes thinner than
#: its measured walls, a plan's walls are hairlines (fitted on the varied style's tuning seed 5000:
#: 0.32-0.42 on the hairline and faint plans whose walls the opening took, 0.95 and more elsewhere)
HAIRLINE_SHARE = 0.6


def hairline_walls(ink: np.ndarray, thickness: float, *, min_length: float = 40.0) -> bool:
    """Whether the plan's walls are lines thinner than the ``thickness`` measured: one-pixel walls
    beside door marks, text or furniture drawn as heavy as 3 px, which the measure goes by."""
    import cv2

    filled = fill_bands(ink, max(6.0, thickness * 1.5)).astype(np.uint8)
    k = max(2, int(np.ceil(thickness * 0.6)))
    length = int(max(min_length, 4 * thickness))
    kept = _long_lines(cv2.morphologyEx(filled, cv2.MORPH_OPEN, np.ones((k, k), np.uint8)), length)
    return bool(kept.sum() < HAIRLINE_SHARE * _long_lines(filled, length).sum())


def _long_lines(mask: np.ndarray, length: int) -> np.ndarray:
    import cv2

    lines = np.zeros_like(mask)
    for se in _line_elements(length):
        lines |= cv2.morphologyEx(mask, cv2.MORPH_OPEN, se)
    return lines


def _line_elements(length: int) -> list[np.ndarray]:

    horizontal = np.ones((1, length), np.uint8)
    vertical = np.ones((length, 1), np.uint8)
    diagonal = np.eye(int(length / 1.41), dtype=np.uint8)
    return [horizontal, vertical, diagonal, diagonal[:, ::-1].copy()]


def _reconstruct(candidates: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """Connected pieces of ``candidates`` that touch ``seeds``, or are big on their own."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats(candidates.astype(np.uint8), connectivity=8)
    keep = _hit(labels, n, seeds) | (stats[:, cv2.CC_STAT_AREA] > 0.002 * candidates.size)
    keep[0] = False
    return keep[labels].astype(np.uint8)


def _hit(labels: np.ndarray, n: int, seeds: np.ndarray) -> np.ndarray:
    """Which of the ``n`` labels (0 never) have a pixel under ``seeds``."""
    hit = np.zeros(n, bool)
    hit[np.unique(labels[seeds.astype(bool) & (labels > 0)])] = True
    return hit


def window_bands(ink: np.ndarray, thickness: float, *, min_runs: int = 3) -> np.ndarray:
    """Window symbols: ``min_runs`` or more thin lines running along the wall in one wall-wide band.

    A solid wall reads as one run of ink across the band, an outline or hatched wall as two (the
    hatching is not along the wall), a window as its frame plus one or two glazing lines — or, in
    plans like R3D's, as just two lines between solid walls (see :func:`_between_walls`).
    """
    import cv2

    band = int(round(thickness)) + 6
    length = int(max(16, 2 * thickness))
    out = np.zeros(ink.shape, bool)
    for axis in (0, 1):
        k = ink if axis == 0 else ink.T
        lines = cv2.morphologyEx(k.astype(np.uint8), cv2.MORPH_OPEN, np.ones((1, length), np.uint8))
        starts = (lines[1:] > lines[:-1]).astype(np.float32)  # a line begins below a non-line row
        starts = np.vstack([lines[:1].astype(np.float32), starts])
        runs = cv2.boxFilter(starts, -1, (1, band), normalize=False, borderType=cv2.BORDER_CONSTANT)
        solid = cv2.boxFilter(lines.astype(np.float32), -1, (1, band), normalize=True,
                              borderType=cv2.BORDER_CONSTANT)
        cand = (runs >= min_runs) & (solid < 0.75)
        cand = cv2.morphologyEx(cand.astype(np.uint8), cv2.MORPH_OPEN, np.ones((1, length), np.uint8))
        cand = cv2.dilate(cand, np.ones((band // 2 * 2 + 1, 1), np.uint8)) & \
            cv2.dilate(lines, np.ones((3, 1), np.uint8))
        cand = cv2.morphologyEx(cand, cv2.MORPH_CLOSE, np.ones((band, 3), np.uint8))
        cand = cv2.erode(cand, np.ones((5, 1), np.uint8))  # the frame lines sit just outside the wall band
        out |= (cand > 0) if axis == 0 else (cand > 0).T
    return drop_small(out, min_area=2 * thickness * thickness)


def _junction(walls: np.ndarray, x: int, y: int, gw: int, gh: int, thickness: float, *,
              runs_on: np.ndarray | None = None) -> bool:
    """A gap whose two ends run on, on one side, into walls at least 1.6 gap widths long is the
    mouth of a corridor (a junction), not a door: door leaves are a gap width long at most, and
    on one end only, or half as long on both. The other side must be a corridor too: walls run on
    there as well, straight away (the gap's line crosses a corridor) or beyond a crossing up to two
    gap widths wide (a four-way crossing); or a wall closes it within four gap widths (a T), else it
    is an entrance at a corridor's end.

    ``runs_on`` (default ``walls``) is what the two crossing tests follow: walls and the doors found
    in them, so a door by a crossing's corner does not end its wall. The T test keeps to walls: with
    doors counted, a corridor ending in a door to a room looks like a T.
    """
    h = walls.shape[0]
    reach = int(1.6 * gw)
    t = int(np.ceil(thickness)) + 2
    ends = ((max(0, x - t), x), (x + gw, x + gw + t))
    runs_on = walls if runs_on is None else runs_on

    def channel(grid, sign, skip=0):
        y0 = y - skip if sign < 0 else y + gh + skip
        rows = slice(max(0, y0 - reach), max(0, y0)) if sign < 0 else slice(y0, min(h, y0 + reach))
        return all(s.size and s.any(axis=1).mean() >= 0.7 for s in (grid[rows, a:b] for a, b in ends))

    for sign in (-1, 1):
        if channel(runs_on, sign) and any(channel(runs_on, -sign, skip) for skip in range(0, 2 * gw + 1)):
            return True
    return (channel(walls, -1) and _wall_across(walls, x + gw // 2, y, gh, 1, 4 * gw)) or \
        (channel(walls, 1) and _wall_across(walls, x + gw // 2, y, gh, -1, 4 * gw))


def _run(walls: np.ndarray, rows: slice, x: int, step: int, n: int) -> int:
    """How far (px, at most ``n``) the wall in ``rows`` runs on along them from column ``x`` (step -1:
    leftwards from ``x - 1``; 1: rightwards from ``x``), over breaks of up to 2 px (as at the gap's end)."""
    seg = walls[rows, x:x + n] if step > 0 else walls[rows, max(0, x - n):x][:, ::-1]
    off = np.append(seg.mean(axis=0) < 0.5, [True] * 3)
    return int(np.flatnonzero(off[:-2] & off[1:-1] & off[2:])[0])


def _swing_symbol(walls: np.ndarray, ink: np.ndarray, x: int, y: int, gw: int, gh: int) -> bool:
    """Whether door leaves and arcs fill the square beside the gap on one side (an arc's radius
    deep): thin ink under every column of the gap, and in every row of the first half-width, at the
    gap or just past its ends (a double door's leaves are half as long). A corridor's mouth that
    looks like a junction is empty there."""
    h, w = walls.shape
    cols = slice(x + 1, x + gw - 1)
    # by the gap, the leaf stands at a jamb or the arc leaves one: look a few px past the gap's ends
    ends = slice(max(0, x - 3), min(w, x + gw + 3))
    reach = gw + gh  # the arc's radius, from a hinge in the wall
    for rows in (slice(max(0, y - reach), y), slice(y + gh, min(h, y + gh + reach))):
        sym = ink[rows, cols] & ~walls[rows, cols]
        if sym.shape[0] < gw // 2 or sym.shape[1] < 2:
            continue
        near = ink[rows, ends] & ~walls[rows, ends]
        near = near[::-1] if rows.stop == y else near  # rows ordered outward from the gap
        if sym.any(axis=0).mean() >= 0.8 and near[:max(3, gw // 2)].any(axis=1).mean() >= 0.8:
            return True
    return False


def _swing_arc(ink: np.ndarray, walls: np.ndarray, x: int, y: int, gw: int, gh: int, *, share: float = 0.7) -> bool:
    """Whether a door's swing is drawn beside the gap: ink (not walls) along a quarter circle as wide
    as the gap centred on one of its ends, or two half as wide from both (a double door), on one side
    of the wall, at ``share`` of the angles they sweep. Stricter than :func:`_swing_symbol`, for gaps
    too wide to bridge on any ink beside them."""
    h, w = ink.shape
    angles = np.deg2rad(np.linspace(12, 78, 23))

    def swept(hinge_x, along, face_y, out, r):
        slack = np.arange(-max(3, int(0.08 * r)), max(3, int(0.08 * r)) + 1)
        radius = r + slack[:, None]  # (slack, angle)
        xs = np.rint(hinge_x + along * radius * np.cos(angles)).astype(int)
        ys = np.rint(face_y + out * radius * np.sin(angles)).astype(int)
        inside = (xs >= 0) & (xs < w) & (ys >= 0) & (ys < h)
        hit = np.zeros(xs.shape, bool)
        hit[inside] = ink[ys[inside], xs[inside]] & ~walls[ys[inside], xs[inside]]
        return hit.any(axis=0).mean() >= share

    for face_y, out in ((y, -1), (y + gh, 1)):
        if swept(x, 1, face_y, out, gw) or swept(x + gw, -1, face_y, out, gw) or \
                (swept(x, 1, face_y, out, gw / 2) and swept(x + gw, -1, face_y, out, gw / 2)):
            return True
    return False


def _wall_across(walls: np.ndarray, col: int, y: int, gh: int, sign: int, reach: float) -> bool:
    """Whether a wall crosses column ``col`` within ``reach`` px beyond the gap on side ``sign``."""
    h = walls.shape[0]
    rows = slice(max(0, int(y - reach)), y) if sign < 0 else slice(y + gh + 1, min(h, int(y + gh + 1 + reach)))
    return bool(walls[rows, col].any())


def _between_walls(bands: np.ndarray, walls: np.ndarray, thickness: float, *,
                   max_length: float = np.inf) -> np.ndarray:
    """Keep bands up to ``max_length`` long that sit in a wall line: ``walls`` continues at both
    ends along the band's long axis (pass solid walls only to demand solid flanks)."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats(bands.astype(np.uint8), connectivity=8)
    keep = np.zeros(n, bool)
    reach = 4
    h, w = walls.shape
    for i in range(1, n):
        x, y, bw, bh, _ = stats[i]
        if max(bw, bh) < 2 * thickness or max(bw, bh) > max_length or min(bw, bh) > 2 * thickness + 8:
            continue
        if bw >= bh:
            ends = walls[y:y + bh, max(0, x - reach):x], walls[y:y + bh, x + bw:min(w, x + bw + reach)]
        else:
            ends = walls[max(0, y - reach):y, x:x + bw], walls[y + bh:min(h, y + bh + reach), x:x + bw]
        keep[i] = all(e.size and e.mean() > 0.5 for e in ends)
    return keep[labels]


def inline_leaves(rgb: np.ndarray, walls: np.ndarray, ink: np.ndarray, thickness: float, *,
                  max_gap: float) -> np.ndarray:
    """Sliding door leaves drawn in the line of a wall but darker (ink on a coloured, grey, pale or
    outline wall), which the wall mask took for wall: a door-long run of wall (or ink) pixels far
    darker than the wall just beyond both its ends. Returns the runs as door bands. Plans whose
    walls are mostly dark give none (leaves and wall look alike there: see ``offset_leaves``)."""
    import cv2

    out = np.zeros(walls.shape, bool)
    lum = rgb.astype(np.float32).mean(axis=2)
    if walls.sum() < 100:
        return out
    wall_lum = float(np.median(lum[walls]))
    if wall_lum < 75:
        return out
    # leaf ink the wall mask dropped counts too (it is thinner than the wall)
    odd = (walls | ink) & (lum < 0.5 * wall_lum)
    t = int(np.ceil(thickness))
    for axis in (1, 0):
        o, w, v = (odd, walls, lum) if axis == 1 else (odd.T, walls.T, lum.T)
        # the two leaves sit a pixel or two apart across the wall: close them into one run
        run = cv2.morphologyEx(o.astype(np.uint8), cv2.MORPH_CLOSE, np.ones((3, 5), np.uint8))
        n, labels, stats, _ = cv2.connectedComponentsWithStats(run, connectivity=8)
        band = out if axis == 1 else out.T  # a view: writing it writes ``out``
        for i in range(1, n):
            x, y, gw, gh, _ = stats[i]
            if gw < 20 or gw > max_gap or gh > 2 * t + 2:
                continue
            # the wall runs on in the run's own rows (a leaf standing open beside a wall does not)
            rows = slice(y, y + gh)
            mine = labels[rows, x:x + gw] == i
            if not w[rows, x:x + gw][mine].any():  # the wall mask dropped them: bridge_gaps sees the gap
                continue
            inside = v[rows, x:x + gw][mine].mean()
            ends = [(w[rows, a:b] & ~o[rows, a:b], v[rows, a:b]) for a, b in ((max(0, x - 8), x), (x + gw, x + gw + 8))]
            if all(m.shape[1] == 8 and m.any(axis=0).all() and m.any(axis=1).mean() >= 0.6
                   and vals[m].mean() > inside + 35 for m, vals in ends) and _offset_halves(o[rows, x:x + gw]):
                # the whole wall's depth there, so no sliver of wall is left to block the way
                deep = slice(max(0, y - t), y + gh + t)
                band[deep, x:x + gw] |= w[deep, x:x + gw] | (labels[deep, x:x + gw] == i)
    return out


def offset_leaves(rgb: np.ndarray, walls: np.ndarray, ink: np.ndarray, thickness: float, *,
                  max_gap: float) -> np.ndarray:
    """Sliding doors drawn like the wall itself (dark ink in a dark thin wall): two straight leaves
    in the wall's line, offset across it, overlapping in the middle. Along each wall line the ink's
    mass and depth (centroid across the line) show them as two even runs at different depths,
    with a thicker overlap between. Returns their spans as door bands."""
    import cv2

    lum = rgb.astype(np.float32).mean(axis=2)
    dark = np.clip(np.percentile(lum, 90) - lum, 0, None) / 255
    t = int(np.ceil(thickness))
    reach = int(max_gap)
    out = np.zeros(walls.shape, bool)
    for axis in (1, 0):
        w, d, k = (walls, dark, ink) if axis == 1 else (walls.T, dark.T, ink.T)
        band = out if axis == 1 else out.T  # a view: writing it writes ``out``
        lines = cv2.morphologyEx(w.astype(np.uint8), cv2.MORPH_OPEN, np.ones((1, 21), np.uint8))
        n, _, stats, _ = cv2.connectedComponentsWithStats(lines, connectivity=8)
        for x, y, gw, gh, _ in stats[1:]:
            if gh > 2 * t + 2 or gw < 30:
                continue
            # the line's own rows, on past its ends (the door may have cut the wall mask there)
            yc = y + gh // 2
            rows, cols = slice(max(0, yc - t - 1), yc + t + 2), slice(max(0, x - reach), x + gw + reach)
            prof = d[rows, cols]
            mass = prof.sum(axis=0)
            depth = (prof * np.arange(prof.shape[0])[:, None]).sum(axis=0) / np.maximum(mass, 1e-3)
            solid = k[rows, cols].any(axis=0)
            deep = slice(max(0, yc - t), yc + t + 1)
            for s, e in _leaf_pairs(mass, depth, max_gap):
                if solid[s:e].all():  # leaves are unbroken ink (a swing door's opening is not)
                    a, b = cols.start + s, cols.start + e
                    band[deep, a:b] |= w[deep, a:b]
    return out


def _leaf_pairs(mass: np.ndarray, depth: np.ndarray, max_gap: float, k: int = 6) -> list[tuple[int, int]]:
    """(start, end) of the stretches of a wall line's profile that are two straight, even leaves of
    equal mass at different depths, meeting at an overlap thicker than either."""
    found = []
    n = len(mass)
    if n < 6 * k + 1:
        return []
    smooth_mass, smooth_depth = _median3(mass), _median3(depth)  # anti-aliasing specks
    # medians of the 2k positions ending k before / starting k after each j, for every j at once
    win = np.lib.stride_tricks.sliding_window_view
    med_m, med_c = np.median(win(mass, 2 * k), axis=1), np.median(win(depth, 2 * k), axis=1)
    js = np.arange(3 * k, n - 3 * k)
    ma, mb, ca, cb = med_m[js - 3 * k], med_m[js + k], med_c[js - 3 * k], med_c[js + k]
    excess = np.convolve(mass, np.ones(3) / 3, mode="same")[js] - np.maximum(ma, mb)
    peak = (mass[js] >= mass[js - 1]) & (mass[js] >= mass[js + 1])
    ok = peak & (excess >= 0.6) & (np.abs(ca - cb) >= 0.7) & (np.abs(ma - mb) <= 0.4)
    for i in np.flatnonzero(ok):
        j = int(js[i])
        half = min(j - _leaf_end(smooth_mass, smooth_depth, j - k, -1, ma[i], ca[i]),
                   _leaf_end(smooth_mass, smooth_depth, j + k, 1, mb[i], cb[i]) - j)
        if half < 10 or 2 * half > max_gap:
            continue
        # leaves are solid lines, even along their length (unlike hatching, or a crossing wall)
        if max(np.std(mass[j - half + 2:j - k]), np.std(mass[j + k:j + half - 2])) <= 0.2:
            found.append((float(excess[i]), j - half, j + half))
    # a leaf's far end against the wall is thicker too: of overlapping stretches keep the thickest middle
    out: list[tuple[int, int]] = []
    for _, s, e in sorted(found, reverse=True):
        if all(e <= s2 or s >= e2 for s2, e2 in out):
            out.append((s, e))
    return out


def _leaf_end(mass: np.ndarray, depth: np.ndarray, start: int, step: int, m0: float, c0: float) -> int:
    """The last position from ``start`` (going ``step``) where the profile is still one straight leaf."""
    i = start
    while 0 <= i + step < len(mass) and abs(mass[i + step] - m0) <= 0.3 and abs(depth[i + step] - c0) <= 0.3:
        i += step
    return i


def _median3(a: np.ndarray) -> np.ndarray:
    return np.median(np.lib.stride_tricks.sliding_window_view(np.pad(a, 1, mode="edge"), 3), axis=1)


def _touching(mask: np.ndarray, other: np.ndarray) -> np.ndarray:
    """The connected pieces of ``mask`` that touch ``other``."""
    import cv2

    n, labels = cv2.connectedComponents(mask.astype(np.uint8), connectivity=8)
    return _hit(labels, n, cv2.dilate(other.astype(np.uint8), np.ones((3, 3), np.uint8)))[labels]


def _offset_halves(run: np.ndarray) -> bool:
    """Whether the ink of a run's first and last thirds lies at different depths across the wall:
    the two leaves of a sliding door do; a window's line through the wall's middle does not."""
    third = max(1, run.shape[1] // 3)
    depth = []
    for part in (run[:, :third], run[:, -third:]):
        ys = np.nonzero(part)[0]
        if ys.size == 0:
            return False
        depth.append(ys.mean())
    return abs(depth[0] - depth[1]) >= 1.0


def bridge_gaps(walls: np.ndarray, ink: np.ndarray, thickness: float, *, max_gap: float,
                swing_gap: float | None = None):
    """Door and window bands across gaps between collinear wall ends (horizontal and vertical walls),
    up to ``max_gap`` long, or ``swing_gap`` where a door's swing is drawn beside the gap."""
    swing_gap = max(max_gap, swing_gap or 0.0)
    found = {axis: np.zeros(walls.shape, bool) for axis in (1, 0)}
    flips = {1: lambda a: a, 0: np.transpose}  # gaps along x (horizontal walls), then along y
    candidates = {axis: _gap_candidates(flip(walls), thickness, max_gap, swing_gap) for axis, flip in flips.items()}
    # twice: the second pass knows the other axis's doors, so a corridor wall with a door by its
    # corner still runs on past a junction (see _junction)
    for _ in range(2):
        doors = np.zeros(walls.shape, bool)
        windows = np.zeros(walls.shape, bool)
        for axis, flip in flips.items():
            d, win = _bridge_rows(flip(walls), flip(ink), thickness, (max_gap, swing_gap), candidates[axis],
                                  runs_on=flip(walls | found[1 - axis]))
            d, win = flip(d), flip(win)
            found[axis] = d
            doors |= d & ~windows
            windows |= win & ~doors
    return doors & ~walls, windows & ~walls


def _gap_candidates(walls: np.ndarray, thickness: float, max_gap: float, swing_gap: float) -> tuple:
    """Candidate gap pixels along rows: (between collinear horizontal wall pieces, by a corner, and
    between pieces up to ``swing_gap`` apart).

    Only horizontal pieces anchor the closing, so a vertical wall or an open door leaf standing
    beside a gap cannot be bridged to, except by a door at a corner (the second mask).
    """
    import cv2

    along = max(8, int(round(2.5 * thickness)))
    w8 = walls.astype(np.uint8)
    vertical = cv2.morphologyEx(w8, cv2.MORPH_OPEN, np.ones((along, 1), np.uint8))
    # what is left once vertical runs go: horizontal walls, down to the short stub between a corner
    # and a door jamb; strokes narrower than most of a wall (door leaves) go too
    short = max(3, int(np.ceil(0.8 * thickness)))
    horizontal = cv2.morphologyEx(w8 & (1 - vertical), cv2.MORPH_OPEN, np.ones((1, short), np.uint8))
    # anchors may stand a junction's width beyond the gap (the stem of a T was removed above)
    length = int(max_gap + 2 * thickness) | 1
    closed = _closed_rows(horizontal, length)
    # a door by a corner: an open leaf as thick as the wall, lying along the crossing wall, can hide the
    # short jamb between them, leaving the gap no horizontal anchor on that side; the crossing wall
    # anchors it then (where a door's swing symbol stands beside the gap, see _gap_bands); only in rows
    # of a horizontal piece, so that the space between two leaves lying open along crossing walls is not
    # a candidate
    wide = int(swing_gap + 2 * thickness) | 1
    in_line = cv2.dilate(horizontal, np.ones((1, 2 * wide + 1), np.uint8)) > 0
    by_corner = _closed_rows(w8, wide) & ~walls & ~closed & in_line
    farther = _closed_rows(horizontal, wide) & ~walls if wide > length else None
    return closed & ~walls, by_corner, farther


def _bridge_rows(walls: np.ndarray, ink: np.ndarray, thickness: float, gaps: tuple, candidates: tuple, *,
                 runs_on: np.ndarray | None = None):
    """Gaps along rows between collinear horizontal wall pieces, as wall-thick bands, from the
    ``candidates`` of :func:`_gap_candidates`; ``gaps``: the widest plain gap and the widest with its
    swing drawn. ``runs_on``: walls and the doors already found in them (see ``_junction``)."""
    (between, by_corner, wide), (plain, swing) = candidates, gaps
    doors, windows = _gap_bands(between, walls, ink, thickness, plain, runs_on=runs_on)
    d, _ = _gap_bands(by_corner, walls, ink, thickness, swing, runs_on=runs_on, by_corner=True, arc_over=plain)
    if wide is not None:  # doors too wide for a plain gap, drawn with their swing
        d |= _gap_bands(wide, walls, ink, thickness, swing, runs_on=runs_on, min_gap=plain, arc_over=plain)[0]
    return doors | d, windows


def _closed_rows(mask: np.ndarray, length: int) -> np.ndarray:
    """``mask`` closed along rows over ``length`` px, as booleans."""
    import cv2

    return cv2.morphologyEx(mask, cv2.MORPH_CLOSE, np.ones((1, length), np.uint8)) > 0


def _gap_bands(gap: np.ndarray, walls: np.ndarray, ink: np.ndarray, thickness: float, max_gap: float, *,
               runs_on: np.ndarray | None, by_corner: bool = False, min_gap: float = 0.0,
               arc_over: float = np.inf):
    """Door and window bands among the candidate ``gap`` pixels: wall-thick bands from ``min_gap`` to
    ``max_gap`` long whose wall continues at both ends and that are not a corridor's mouth; one over
    ``arc_over`` long must have a door's swing drawn beside it (see _swing_arc). ``by_corner`` (one end
    may be a crossing wall) demands a swing symbol beside the band and a wall running on from the other end
    well past the gap's width (an open leaf drawn like a wall is a gap width long at most)."""
    import cv2

    # a wall edge a pixel off straight leaves one-row slivers: keep only bands at least half a wall thick
    gap = cv2.morphologyEx(gap.astype(np.uint8), cv2.MORPH_OPEN,
                           np.ones((max(2, int(thickness * 0.5)), 1), np.uint8))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(gap, connectivity=4)
    doors = np.zeros(walls.shape, bool)
    windows = np.zeros(walls.shape, bool)
    t = max(thickness, 3.0)
    for i in range(1, n):
        x, y, gw, gh, area = stats[i]
        if gw < max(6, 0.6 * t, min_gap) or gw > max_gap or gh > 1.7 * t + 3 or gh < 0.5 * t or area < 0.5 * gw * gh:
            continue
        # the wall must continue on both sides with about the same band (collinear wall ends)
        rows = slice(y, y + gh)
        left = walls[rows, max(0, x - 3):x].any(axis=1).mean() if x >= 1 else 0
        right = walls[rows, x + gw:x + gw + 3].any(axis=1).mean() if x + gw < walls.shape[1] else 0
        if left < 0.5 or right < 0.5:
            continue
        if by_corner:
            runs = max(_run(walls, rows, x, -1, 2 * gw), _run(walls, rows, x + gw, 1, 2 * gw))
            if runs < 1.5 * gw or not _swing_symbol(walls, ink, x, y, gw, gh):
                continue
        elif _junction(walls, x, y, gw, gh, thickness, runs_on=runs_on) and not _swing_symbol(walls, ink, x, y, gw, gh):
            continue
        if gw > arc_over and not _swing_arc(ink, walls, x, y, gw, gh):
            continue
        region = labels[y:y + gh, x:x + gw] == i
        inner = ink[y:y + gh, x + 2:max(x + 3, x + gw - 2)]
        lines_along = inner.mean(axis=1) if inner.size else np.zeros(1)
        # a window is drawn as lines along the whole gap (sliding door leaves reach half way each)
        is_window = (lines_along > 0.8).sum() >= 2 and inner.mean() > 0.12
        target = windows if is_window else doors
        target[y:y + gh, x:x + gw] |= region
    return doors, windows
