"""Stage 2 (Algorithm 1): enclosed free-space regions by 4-connected labelling."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..raster import FOOTPRINT_GAP, border_labels, framed, ridge_width, sheet_groups, shrunk


@dataclass
class Region:
    label: int
    area: int
    centre: tuple  # (x, y) contour centre, moved inside the region when the centre falls outside
    polygon: list  # [[x, y], ...] simplified outer contour
    bbox: tuple  # (x, y, w, h)
    small: bool = False  # below the room floors, kept provisionally (see label_rooms' ``provisional``)


#: the longest side the radius of :func:`enclosing_footprint` is sought at
SEARCH_SIDE = 2048


def building_footprint(barrier: np.ndarray, radius: int) -> np.ndarray:
    """The building's silhouette: walls and openings closed over gaps up to ~``radius`` px, holes filled.

    Free space outside it is the outside, so a room behind a gap the segmenter missed in an outer
    wall (a window drawn as two faint lines, say) still counts as a room.
    """
    import cv2

    if not barrier.any():
        return np.zeros(barrier.shape, bool)
    # the silhouette is coarse: close at a scale where the kernel is ~8 px, then scale back up
    f = max(1, radius // 8)
    h, w = barrier.shape
    # area averages in float: a wall thinner than f px averages below a half, which uint8 rounds to 0
    small = cv2.resize(barrier.astype(np.float32), (max(1, w // f), max(1, h // f)), interpolation=cv2.INTER_AREA) > 0 \
        if f > 1 else barrier
    r = max(1, radius // f)
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1,) * 2)
    pad = r + 2
    # grow the walls until gaps narrower than 2 r close, fill what they enclose, shrink back: a
    # closing would not do (it bridges the gap between two thick pieces, not between two line ends)
    grown = cv2.dilate(framed(small.astype(np.uint8), pad), k)
    filled = (~exterior_mask(grown == 0)).astype(np.uint8)
    inside = cv2.erode(filled, k)[pad:-pad, pad:-pad]
    if f > 1:
        # back at full size the silhouette's edge is f px blocky and may stand up to f px beyond the
        # outer wall: a ring of free space there would join a corridor through its entrance to the
        # outside, so the silhouette is pulled in by f (the walls themselves stay in it)
        inside = cv2.resize(inside, (w, h), interpolation=cv2.INTER_NEAREST)
        # eroded by a disc of radius f, read off the distance to the nearest pixel outside (the frame
        # stands for the paper's edge): linear in pixels, where an f px kernel's erosion costs f times
        # that (20 s for a 65 MP sheet's f of 120); the quarter pixel matches OpenCV's elliptic kernel,
        # which reaches that far beyond f (its 5 x 5 holds (1, 2), 2.24 px out)
        inside = cv2.distanceTransform(framed(inside, 1), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1] > f + 0.25
    return (inside > 0) | barrier


def heavy_strokes(wall: np.ndarray, fraction: float) -> np.ndarray:
    """The walls less their strokes thinner than ``fraction`` of the heavier walls' width (the 90th
    percentile of the wall strokes by length drawn: dimension lines, when a segmenter reads them as
    walls, can be three quarters of the length drawn): the dimension lines, hatching and frame lines a
    segmenter reads as walls round a building drawn in heavier walls. Where the walls are one weight
    (a hairline CAD plan) the kernel is under 2 px and the walls come back as they are."""
    import cv2

    heavy = ridge_width(wall, 0.9) if fraction > 0 else None
    k = int(fraction * heavy) if heavy else 0
    if k < 2:
        return wall
    kernel = np.ones((k, k), np.uint8)
    opened = cv2.morphologyEx(wall.astype(np.uint8), cv2.MORPH_OPEN, kernel)
    # the opening also shaves a heavy wall's ragged edge: give the walls back what lies within k of it
    return (cv2.dilate(opened, kernel) > 0) & wall


def enclosing_footprint(barrier: np.ndarray, radius: int, *, min_inside: float = 0.5) -> np.ndarray:
    """:func:`building_footprint` at the smallest radius, from ``radius`` doubling up to a tenth of
    the plan's size, whose silhouette holds at least ``min_inside`` of the free space within the
    barrier's convex hull.

    A segmentation that misses a stretch of outer wall wider than ``radius`` (a bay, an entrance
    drawn open, a run of windows read as background) leaves the silhouette open, and every room
    then counts as outside; the radius grows until the building closes. A building that is not
    convex (an L, a courtyard) still fills half its hull's free space or more at the first radius.

    The radius is sought on the barrier brought within :data:`SEARCH_SIDE` px (its silhouette is
    coarse anyway) and the chosen one's silhouette drawn at full size: at full size each try of a
    large scan's radius costs seconds."""
    import cv2

    if not barrier.any():
        return building_footprint(barrier, radius)
    g = -(-max(barrier.shape) // SEARCH_SIDE)
    probe = barrier if g == 1 else shrunk(barrier, 1 / g)
    pts = cv2.findNonZero(probe.astype(np.uint8))
    hull = np.zeros(probe.shape, np.uint8)
    cv2.fillConvexPoly(hull, cv2.convexHull(pts), 1)
    within = (hull > 0) & ~probe
    total = int(within.sum())
    limit = max(radius, int(0.1 * max(barrier.shape)))
    footprint = building_footprint(probe, max(1, radius // g))
    while total and (footprint & within).sum() < min_inside * total and radius < limit:
        radius = min(limit, 2 * radius)
        footprint = building_footprint(probe, max(1, radius // g))
    return footprint if g == 1 else building_footprint(barrier, radius)


def sheet_footprint(barrier: np.ndarray, radius: int) -> np.ndarray:
    """:func:`enclosing_footprint` of each building on the sheet (groups of its drawing
    :data:`~floortopo.raster.FOOTPRINT_GAP` apart, see :func:`~floortopo.raster.sheet_groups`),
    united: plans drawn side by side would otherwise share one convex hull, whose free space
    between them grows the closing radius until the plans run together. Each building takes the
    barrier nearer to it than to any other (its text, its dimension lines). A sheet of one
    building gets :func:`enclosing_footprint` itself."""
    import cv2

    small = shrunk(barrier, min(1.0, 512 / max(barrier.shape)))
    groups, buildings = sheet_groups(small, FOOTPRINT_GAP)
    if not buildings:
        return enclosing_footprint(barrier, radius)
    # the sheet cut into the cells of the points nearest each building
    _, nearest = cv2.distanceTransformWithLabels((~np.isin(groups, buildings)).astype(np.uint8), cv2.DIST_L2, 3,
                                                 labelType=cv2.DIST_LABEL_CCOMP)
    cells = cv2.resize(nearest.astype(np.uint16), (barrier.shape[1], barrier.shape[0]),  # 2 bytes a pixel
                       interpolation=cv2.INTER_NEAREST)
    footprint = np.zeros(barrier.shape, bool)
    for cell in np.unique(nearest):
        footprint |= enclosing_footprint(barrier & (cells == cell), radius)
    return footprint


def label_rooms(free: np.ndarray, *, min_area: float = 100.0, relative_min_area: float = 0.0, simplify: float = 1.5,
                footprint=None, max_open: float = 0.25, provisional: float = 1.0):
    """Label enclosed free space; the outside (regions touching the image border) is label 0.
    Regions under ``min_area`` px, or under ``relative_min_area`` times the median area of the
    regions kept so far, are specks (boxes of furniture drawn as heavy as walls are far smaller
    than the rooms). With ``provisional`` < 1, regions down to that fraction of both floors are
    kept too, marked ``small`` (a closet behind its door is as small as a speck: see
    :func:`doorless_small_rooms`).

    With a ``footprint`` (see :func:`building_footprint`), free space outside it is the outside, and
    regions with more than ``max_open`` of their outer outline on the footprint's edge (a notch of
    the building closed over, or a margin round it, not a room) are dropped.

    Returns ``(labels, regions)``: (H, W) int32 labels 1..n (0 = wall, door, outside or speck) and a
    list of :class:`Region`. Uses ``cv2.connectedComponentsWithStats`` (4-connectivity, as the paper:
    8-connectivity leaks through diagonal wall gaps), never a per-pixel Python loop.
    """
    import cv2

    free = np.asarray(free, bool)
    if footprint is not None:
        free = free & footprint
    n, labels, stats, cents = cv2.connectedComponentsWithStats(free.astype(np.uint8), connectivity=4,
                                                               ltype=cv2.CV_32S)
    areas = stats[:, cv2.CC_STAT_AREA]
    candidate = ~border_labels(labels, n)
    candidate[0] = False
    if footprint is not None:
        candidate &= _open_fraction(labels, stats, footprint, candidate & (areas >= provisional * min_area)) <= max_open
    floor = np.full(n, float(min_area))
    if relative_min_area and (candidate & (areas >= min_area)).any():
        floor = np.maximum(floor, relative_min_area * float(np.median(areas[candidate & (areas >= min_area)])))
    keep = candidate & (areas >= provisional * floor)
    new_ids = np.zeros(n, np.int32)
    new_ids[keep] = np.arange(1, keep.sum() + 1)
    relabelled = new_ids[labels]
    regions = []
    for old in np.flatnonzero(keep):
        r = describe_region(relabelled, int(new_ids[old]), tuple(int(v) for v in stats[old][:4]), simplify=simplify)
        r.small = bool(areas[old] < floor[old])
        regions.append(r)
    return relabelled, regions


def doorless_small_rooms(regions: list, doors: list, *, door_area: float) -> set:
    """Labels of the ``small`` regions that are specks after all: a small space is a room (a
    closet, a WC, a wardrobe drawn shallower than its door is wide) only where a door joins it to
    another space and its area is at least ``door_area`` times that door's width squared; a sliver
    beside a door leaf or in a wall has no door of its own, or one far too wide for it."""
    widest = {}
    for d in doors:
        if d.kind == "door":
            for r in d.rooms:
                widest[r] = max(widest.get(r, 0.0), d.width)
    return {r.label for r in regions if r.small and not (r.label in widest and r.area >= door_area * widest[r.label] ** 2)}


def split_at_necks(labels: np.ndarray, regions: list, *, neck: float, ratio: float, min_area: float,
                   thickness: float):
    """Split spaces where they narrow to ``neck`` px or less between two parts each at least
    ``ratio`` times as wide as the neck, and each at least ``min_area`` px: two rooms that a missed
    wall or door, or an opening drawn without a door, let run together meet at a doorway's width,
    much narrower than either room. A corridor that narrows a little, or an L-shaped room, does not.

    The parts are the watershed basins of the space's distance transform from the cores that stay
    once it is eroded by half the neck (``skimage.segmentation.watershed``). Two parts that meet on
    both sides of an island thicker than two walls (inscribed radius over ``thickness``: a desk, a
    counter, a column drawn as an outline) are one room round it; two breaks in one wall between
    two rooms leave an island only a wall thick between them. Updates ``labels`` in place (the
    first part keeps its label, the others take new ones); returns ``(regions, cuts)``, a cut being
    ``(label_a, label_b, (x, y) centre, width px)`` of the line where two parts meet."""
    def parts(reg, mine, grain):
        return _neck_parts(mine, neck / 2 / grain, ratio, min_area / grain ** 2, thickness / grain)

    regions, cuts, _ = _split_spaces(labels, regions, parts, NECK_BOX)
    return regions, cuts


def split_at_names(labels: np.ndarray, regions: list, seeds: dict, *, min_area: float):
    """Split each space that holds names printed apart from each other into a part per name: the
    plan letters each room of an open hall (concourses and a ticket lobby drawn open to each other,
    a kitchen open to its living room) where no wall parts them. ``seeds`` maps a space's label to
    the boxes ``(x0, y0, x1, y1)`` of its names (two or more); each pixel goes to the name it is
    cheapest to walk from, steps dearer near walls (:func:`_seeded_basins`), so the parts meet where
    the space narrows between the names, and a part under ``min_area`` px gives up its name (the
    smallest first: a label by a wall, a fixture's). Updates ``labels`` in place like
    :func:`split_at_necks`; returns ``(regions, cuts, parts)``, ``parts`` mapping each split
    space's label to its parts' labels."""
    def parts(reg, mine, grain):
        x, y = reg.bbox[:2]
        boxes = [tuple(int(round(v)) for v in ((x0 - x) / grain, (y0 - y) / grain, (x1 - x) / grain + 1,
                                                 (y1 - y) / grain + 1))
                 for x0, y0, x1, y1 in seeds.get(reg.label, ())]
        basins = _seeded_basins(mine, boxes, min_area / grain ** 2) if len(boxes) >= 2 else None
        return basins, (_basin_cuts(basins) if basins is not None else [])

    return _split_spaces(labels, regions, parts, NAME_BOX)


def _split_spaces(labels: np.ndarray, regions: list, parts, max_box: int):
    """Each region parted by ``parts(region, mask, grain)`` -> ``(basins 1..k or None, cut lines)``
    on its mask at 1/grain of its size, its box then at most ``max_box`` px: ``(regions, cuts,
    {label: part labels})`` (see :func:`split_at_necks`)."""
    out, cuts, split = [], [], {}
    next_label = int(labels.max()) + 1
    for reg in regions:
        x, y, w, h = reg.bbox
        view = labels[y:y + h, x:x + w]
        mine = view == reg.label
        # a space of a large sheet (an open-plan floor) is parted at a coarser grain: the watershed
        # holds some 30 bytes a pixel of the space's box, 2 GB for a 65 MP sheet's one floor
        grain = max(1, int(np.ceil((w * h / max_box) ** 0.5)))
        basins, cut_lines = parts(reg, mine if grain == 1 else _coarse(mine, grain), grain)
        if basins is not None and grain > 1:
            basins, cut_lines = _fine(basins, mine, grain), [
                (a, b, (grain * (cx + 0.5), grain * (cy + 0.5)), grain * width, pieces)
                for a, b, (cx, cy), width, pieces in cut_lines]
        if basins is None:
            out.append(reg)
            continue
        count = int(basins.max())
        new = np.array([0, reg.label] + list(range(next_label, next_label + count - 1)), np.int32)
        next_label += count - 1
        view[mine] = new[basins[mine]]
        split[reg.label] = [int(v) for v in new[1:]]
        for k in range(1, count + 1):
            ys, xs = np.nonzero(basins == k)
            box = (x + int(xs.min()), y + int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1))
            out.append(describe_region(labels, int(new[k]), box))
        cuts.extend((int(new[a]), int(new[b]), (cx + x, cy + y), width) for a, b, (cx, cy), width, _ in cut_lines)
    return out, cuts, split


def _seeded_basins(mine: np.ndarray, boxes: list, min_area: float):
    """Basin labels 1..k (k >= 2) of the space ``mine``: each pixel goes to the seed box it is
    cheapest to walk from, a step costing the more the nearer the walls (1 / distance to them), so
    the parts meet where the space narrows between the names; every basin at least ``min_area`` px
    (the smallest's seed is given up until they are); None when fewer than two seeds are left."""
    import cv2
    from skimage.graph import MCP_Geometric

    dist = cv2.distanceTransform(np.pad(mine, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    costs = np.where(mine, 1.0 / np.maximum(dist, 1.0), np.inf)
    walks = []
    for x0, y0, x1, y1 in boxes:
        ys, xs = np.nonzero(mine[max(0, y0):max(0, y1), max(0, x0):max(0, x1)])
        if len(ys):
            walks.append(MCP_Geometric(costs).find_costs(list(zip(ys + max(0, y0), xs + max(0, x0))))[0])
    while len(walks) >= 2:
        basins = np.where(mine, np.argmin(walks, axis=0) + 1, 0).astype(np.int32)
        areas = np.bincount(basins.ravel(), minlength=len(walks) + 1)[1:]
        if areas.min() >= min_area:
            return basins
        walks.pop(int(np.argmin(areas)))
    return None


#: the largest box (px) of a space that split_at_necks parts at full size
NECK_BOX = 16_000_000
#: ...and split_at_names (a walk from each name over the space: the parts need no finer grain; at
#: 1 MP Cleveland's names took 2.9 s a build, at 0.25 MP 0.7 s for the same parts, and R3D train's
#: and CVC-FP's training maps are the same but one room more by IoU on CVC-FP)
NAME_BOX = 250_000


def _neck_parts(mine: np.ndarray, half: float, ratio: float, min_area: float, thickness: float):
    """(basins or None, their cut lines) of one space's mask: see :func:`split_at_necks`."""
    import cv2

    dist = cv2.distanceTransform(np.pad(mine, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    n, cores = cv2.connectedComponents((dist > half).astype(np.uint8), connectivity=8)
    basins = _neck_basins(dist, mine, cores, n, ratio * half, min_area) if n > 2 else None
    cut_lines = _basin_cuts(basins) if basins is not None else []
    if basins is not None and any(pieces > 1 for *_, pieces in cut_lines):
        basins = _joined_round_islands(basins, cut_lines, thickness)
        cut_lines = _basin_cuts(basins) if basins is not None else []
    return basins, cut_lines


def _coarse(mine: np.ndarray, grain: int) -> np.ndarray:
    """``mine`` at 1/``grain`` of its size: a cell is in the space where most of it is."""
    import cv2

    h, w = mine.shape
    return cv2.resize(mine.astype(np.uint8) * np.uint8(255), (max(1, w // grain), max(1, h // grain)),
                      interpolation=cv2.INTER_AREA) > 127


def _fine(basins: np.ndarray, mine: np.ndarray, grain: int) -> np.ndarray:
    """Coarse ``basins`` brought back to ``mine``'s size: each pixel of the space takes its cell's
    basin, or where the cell fell outside the space (its edge, a sliver) the nearest basin's
    within a few cells (grown into the space a cell at a time), else basin 1."""
    import cv2

    h, w = mine.shape
    big = np.zeros((h, w), np.float32)  # float: cv2's dilation has no int32 (labels are exact to 2^24)
    up = np.repeat(np.repeat(basins.astype(np.float32), grain, 0), grain, 1)[:h, :w]
    big[:up.shape[0], :up.shape[1]] = up
    big[~mine] = 0
    kernel = np.ones((3, 3), np.uint8)
    for _ in range(2 * grain + 2):
        gap = mine & (big == 0)
        if not gap.any():
            break
        big[gap] = cv2.dilate(big, kernel)[gap]
    big[mine & (big == 0)] = 1
    return big.astype(np.int32)


def _neck_basins(dist, mine, cores, n: int, min_peak: float, min_area: float):
    """Basin labels 1..k (k >= 2) of the cores whose peak reaches ``min_peak``, every basin at least
    ``min_area`` px (the smallest is given up and the rest flooded again until they are); None when
    fewer than two are left."""
    from skimage.segmentation import watershed

    peaks = np.zeros(n, np.float32)
    np.maximum.at(peaks, cores.ravel(), dist.ravel())
    keep = [i for i in range(1, n) if peaks[i] >= min_peak]
    while len(keep) >= 2:
        lut = np.zeros(n, np.int32)
        lut[keep] = np.arange(1, len(keep) + 1)
        basins = watershed(-dist, lut[cores], mask=mine)
        areas = np.bincount(basins.ravel(), minlength=len(keep) + 1)[1:]
        if areas.min() >= min_area:
            return basins
        keep.pop(int(np.argmin(areas)))
    return None


def _joined_round_islands(basins: np.ndarray, cut_lines: list, thickness: float):
    """``basins`` with the pairs that meet along more than one line round an island thicker than
    two walls made one again (relabelled 1..k), or None when fewer than two are left."""
    import cv2

    parent = list(range(int(basins.max()) + 1))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for a, b, _, _, pieces in cut_lines:
        if pieces < 2:
            continue
        both = np.pad((basins == a) | (basins == b), 1)
        island = ~both & ~exterior_mask(~both)
        if island.any() and cv2.distanceTransform(island.astype(np.uint8), cv2.DIST_L2, 3).max() > thickness:
            parent[root(b)] = root(a)
    roots = np.array([root(i) for i in range(len(parent))])
    _, dense = np.unique(roots, return_inverse=True)  # label 0 (outside the space) stays 0
    joined = dense.astype(np.int32)[basins]
    return joined if joined.max() >= 2 else None


def _basin_cuts(basins: np.ndarray) -> list:
    """``(a, b, (x, y), width, pieces)`` for each pair of basins that touch (4-neighbours): the
    centre of the line where they meet (its pixels on the left or upper side of each touching
    pair), that line's length, and how many separate lines it is."""
    import cv2

    sides = {}
    for da, db, (ys, xs) in ((basins[:, :-1], basins[:, 1:], np.nonzero(basins[:, :-1] != basins[:, 1:])),
                             (basins[:-1, :], basins[1:, :], np.nonzero(basins[:-1, :] != basins[1:, :]))):
        a, b = da[ys, xs], db[ys, xs]
        ok = (a > 0) & (b > 0)
        for u, v, py, px in zip(a[ok], b[ok], ys[ok], xs[ok]):
            sides.setdefault((min(u, v), max(u, v)), []).append((px, py))
    cuts = []
    for (a, b), pts in sorted(sides.items()):
        pts = np.asarray(pts, int)
        line = np.zeros(basins.shape, np.uint8)
        line[pts[:, 1], pts[:, 0]] = 1
        pieces = cv2.connectedComponents(cv2.dilate(line, np.ones((3, 3), np.uint8)), connectivity=8)[0] - 1
        extent = pts.max(0) - pts.min(0) + 1
        cuts.append((int(a), int(b), (float(pts[:, 0].mean()), float(pts[:, 1].mean())), float(extent.max()), pieces))
    return cuts


def thinly_closed(labels: np.ndarray, regions: list, heavy: np.ndarray, light: np.ndarray, exterior: np.ndarray,
                  *, min_share: float) -> set:
    """Labels of the spaces that only the footprint's gap closing encloses (they meet ``exterior``,
    the free space joined to the image border) and whose outline runs along ``heavy`` barrier for
    under ``min_share`` of what it runs along ``heavy`` or ``light`` (thin strokes, the outside):
    margins fenced by dashed dimension lines and frames, not rooms. A room behind a missed stretch
    of outer wall still runs along heavy walls on its other sides."""
    if not regions:
        return set()
    n = int(labels.max()) + 1
    edge = _outline(labels)
    on_heavy, on_light = (_outline_touching(labels, edge, n, m) for m in (heavy, light))
    share = np.divide(on_heavy, on_heavy + on_light, out=np.ones(n), where=on_heavy + on_light > 0)
    open_ = np.bincount(labels[exterior], minlength=n) > 0
    return {r.label for r in regions if open_[r.label] and share[r.label] < min_share}


def _open_fraction(labels: np.ndarray, stats: np.ndarray, footprint: np.ndarray, which: np.ndarray) -> np.ndarray:
    """Per label (of the labels ``which``; 0 for the rest): the share of its outer outline that
    touches the outside of the footprint. Holes are left out: the text, furniture and dimension
    figures in a space, or the building a margin runs round, are not where it meets the outside,
    and their outlines made a margin fenced by dimension lines look enclosed."""
    import cv2

    outside = cv2.dilate((~footprint).astype(np.uint8), np.ones((3, 3), np.uint8)) > 0
    share = np.zeros(len(stats))
    for k in np.flatnonzero(which):
        x, y, w, h = (int(v) for v in stats[k][:4])
        contours, _ = cv2.findContours((labels[y:y + h, x:x + w] == k).astype(np.uint8), cv2.RETR_EXTERNAL,
                                       cv2.CHAIN_APPROX_NONE)
        points = np.concatenate(contours)[:, 0]
        share[k] = outside[y + points[:, 1], x + points[:, 0]].mean()
    return share


def _outline(labels: np.ndarray) -> np.ndarray:
    """The labelled pixels with an unlabelled one among their 8 neighbours."""
    import cv2

    return (labels > 0) & (cv2.erode((labels > 0).astype(np.uint8), np.ones((3, 3), np.uint8)) == 0)


def _outline_touching(labels: np.ndarray, outline: np.ndarray, n: int, mask: np.ndarray) -> np.ndarray:
    """Per label 0..n-1: how many of its ``outline`` pixels have a ``mask`` pixel among their 8
    neighbours (or are one)."""
    import cv2

    near = cv2.dilate(np.asarray(mask, np.uint8), np.ones((3, 3), np.uint8)) > 0
    return np.bincount(labels[outline & near], minlength=n)


def describe_region(labels: np.ndarray, label: int, bbox: tuple | None = None, *, simplify: float = 1.5) -> Region:
    """Area, contour centre (moved inside when it falls outside), simplified outline and box of one label."""
    import cv2

    if bbox is None:
        ys, xs = np.nonzero(labels == label)
        bbox = (int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1))
    x, y, w, h = bbox
    crop = (labels[y:y + h, x:x + w] == label).astype(np.uint8)
    contours, _ = cv2.findContours(crop, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    contour = max(contours, key=cv2.contourArea)
    poly = cv2.approxPolyDP(contour, simplify, True)[:, 0, :] + [x, y]
    m = cv2.moments(crop, binaryImage=True)
    cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
    if not crop[min(h - 1, max(0, int(cy))), min(w - 1, max(0, int(cx)))]:
        dist = cv2.distanceTransform(crop, cv2.DIST_L2, 3)
        cy, cx = np.unravel_index(np.argmax(dist), dist.shape)
    return Region(int(label), int(m["m00"]), (float(cx + x), float(cy + y)), poly.astype(float).tolist(), bbox)


def exterior_mask(free: np.ndarray) -> np.ndarray:
    """Free space connected to the image border: the outside of the building."""
    import cv2

    n, labels = cv2.connectedComponents(np.asarray(free, np.uint8), connectivity=4)
    border = border_labels(labels, n)
    border[0] = False
    return border[labels]


def enclosed_fixtures(labels: np.ndarray, regions: list, doors: list, outside: np.ndarray, *,
                      reach: float, max_share: float = 0.5) -> set:
    """Labels of spaces that are furniture drawn closed, not rooms: spaces with no door or opening
    of any kind which, together with the door-less spaces they touch, have across the lines round
    them (within ``reach`` px) one other space only, and not the outside, and take under
    ``max_share`` of that space's area. A car in a garage (its body and windows three such
    spaces), a bath tub, a counter or a fireplace drawn as a closed outline seals off free space
    like this; a room has a way in, or walls shared with two spaces. Furniture is smaller than half
    the room it stands in: a row of offices drawn closed along a corridor, with no doors drawn (an
    evacuation plan), is rooms, though a thick outer wall hides the outside behind them.
    """
    import cv2

    with_ways = {r for d in doors for r in d.rooms}
    area = {r.label: r.area for r in regions}
    m = int(np.ceil(reach))
    kernel = np.ones((2 * m + 1, 2 * m + 1), np.uint8)
    near, by_outside = {}, set()
    for r in regions:
        if r.label in with_ways:
            continue
        x, y, w, h = r.bbox
        box = (slice(max(0, y - m), y + h + m), slice(max(0, x - m), x + w + m))
        mine = labels[box] == r.label
        ring = (cv2.dilate(mine.astype(np.uint8), kernel) > 0) & ~mine
        near[r.label] = set(np.unique(labels[box][ring]).tolist()) - {0}
        if outside[box][ring].any():
            by_outside.add(r.label)
    found, seen = set(), set()
    for start in near:
        if start in seen:
            continue
        group, todo = set(), [start]
        while todo:  # the door-less spaces that touch each other
            label = todo.pop()
            if label not in group:
                group.add(label)
                todo.extend(n for n in near[label] if n in near)
        seen |= group
        around = set().union(*(near[g] for g in group)) - group
        host = next(iter(around)) if len(around) == 1 else None
        if host is not None and not group & by_outside and sum(area[g] for g in group) < max_share * area[host]:
            found |= group
    return found


def lone_frames(regions: list, doors: list, footprint: np.ndarray, *, max_share: float) -> set:
    """Labels of the spaces that are a part of the sheet on their own: the only space of a footprint
    part under ``max_share`` of the largest part, with no door or opening. That is a title
    cartouche, a legend or a stamp drawn closed beside the plan, not a building: one nobody can
    enter is no place on a route either."""
    import cv2

    # the parts labelled within SEARCH_SIDE px: a full-size label image of a 65 MP sheet is 260 MB
    f = min(1.0, SEARCH_SIDE / max(footprint.shape))
    n, parts = cv2.connectedComponents(shrunk(footprint, f).astype(np.uint8), connectivity=8)
    if n <= 2 or not regions:
        return set()
    area = np.bincount(parts.ravel(), minlength=n)
    area[0] = 0
    h, w = parts.shape
    # a contour point of a region is one of its pixels, so its cell is set
    part_of = {r.label: int(parts[min(h - 1, int(r.polygon[0][1] * f)), min(w - 1, int(r.polygon[0][0] * f))])
               for r in regions if r.polygon}
    per_part = np.bincount(list(part_of.values()), minlength=n)
    entered = {label for d in doors for label in d.rooms}
    return {label for label, part in part_of.items()
            if part and per_part[part] == 1 and area[part] < max_share * area.max() and label not in entered}


def islands(labels: np.ndarray, regions: list, doors: list, *, max_share: float, max_elongation: float) -> set:
    """Labels of the spaces that lie in a hole of one other space (wholly inside its outline, walls
    and all) and are under ``max_share`` of its area, and whose doors lead only into it or into
    each other: a car in its garage, a sofa or a kitchen island drawn closed, columns boxed in a
    hall. A closet opens off its room too, but its walls stand on the room's outline, not in it.
    A space as long and thin as a corridor (elongation ``max_elongation`` or more, see
    :func:`~floortopo.graph.corridors.region_shape`) is no host: a corridor loops round a core of
    rooms (a university floor's labs and toilets)."""
    from .corridors import region_shape

    by_label = {r.label: r for r in regions}
    n = int(labels.max()) + 1
    host_of = {}
    for host in sorted(regions, key=lambda r: -r.area):
        x, y, w, h = host.bbox
        mine = labels[y:y + h, x:x + w] == host.label
        hole = ~mine & ~exterior_mask(~mine)
        if not hole.any() or region_shape(mine).elongation >= max_elongation:
            continue
        inside = np.bincount(labels[y:y + h, x:x + w][hole], minlength=n)
        for label in np.flatnonzero(inside):
            r = by_label.get(int(label))
            if r is not None and label not in host_of and inside[label] >= 0.9 * r.area and r.area < max_share * host.area:
                host_of[int(label)] = host.label
    found = set()
    for label, host in host_of.items():
        leads = {o for d in doors if label in d.rooms for o in d.rooms if o != label}
        if all(o == host or host_of.get(o) == host for o in leads):
            found.add(label)
    return found
