"""Stage 4: which spaces are corridors — text (the paper's rule) and shape together."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .semantic import is_corridor_name, text_role


@dataclass(frozen=True)
class Shape:
    width: float  # its wider parts' width, px (see region_shape's width_quantile)
    elongation: float  # length / width, with length = area / width
    median_width: float | None = None  # twice the median ridge; None: as width


def region_shape(region_mask: np.ndarray, *, hole_fraction: float = 0.25, width_quantile: float = 0.9) -> Shape:
    """Width and elongation of a space, with holes under ``hole_fraction`` of its area filled first:
    furniture drawn in a room would make it measure as a ring of narrow passages. The space is
    framed by one pixel first, so what it leaves of its box at the edge counts as one more hole (a
    nearly rectangular space measures as its box, with its doorways' pockets).

    The width is twice the ``width_quantile`` of the distance-transform ridge, by length: a room's
    fixtures and counters drawn as lines from its walls cut it into narrow bays, and the median of
    its ridge is a bay's width, where a corridor's ridge runs at one width from end to end. With the
    median, rooms measured as corridors and merged into them: tuning sets, unet maps, median -> 0.9:
    R3D train rooms 74.7 -> 79.1 %, doors 70.9 -> 76.1 %; CVC-FP's training families rooms 68.6 ->
    71.2 %, rooms by IoU R/P 57.6/50.7 -> 63.4/54.3; synthetic seeds 5000 and 9600 rooms 95.5 ->
    95.8 %, intersections 96.1 % either way with FP 21.1 -> 15.8 % (0.75 and 0.97 gave less).
    ``median_width`` keeps the median, for the rule that a sliver narrower than people walk is no
    corridor (with the wider width a sliver in a floorplancad plan passed, and ten rooms merged into
    it)."""
    from ..raster import fill_small_holes, framed, has_holes, ridge_widths

    area = float(region_mask.sum())
    if area == 0:
        return Shape(0.0, 0.0, 0.0)
    box = framed(region_mask.astype(bool))
    max_hole = int(hole_fraction * area)
    if has_holes(box):
        m = fill_small_holes(box, max_hole)
    else:  # the rest is one piece, the frame's: no labelling needed to measure it
        m = np.ones_like(box) if box.size - area <= max_hole else box
    m = m.astype(np.uint8)
    area = float(m.sum())
    width, median = (1.0 if w is None else w for w in ridge_widths(framed(m), (width_quantile, 0.5)))
    return Shape(width, area / width / width, median)


def is_corridor(name: str | None, shape: Shape, doors: int, *, min_elongation: float = 4.0,
                min_doors: int = 3, min_width: float = 0.0) -> bool:
    """A named corridor ("Corridor 2600", "Hall") is one, and so is a very long, thin space serving
    several doors whatever its text; otherwise a name (not just a room number) makes a room, and an
    unnamed space is a corridor when it is long and thin and serves several doors. Spaces
    narrower than ``min_width`` never are.
    """
    if is_corridor_name(name):
        return True
    if (shape.width if shape.median_width is None else shape.median_width) < min_width:
        return False  # a sliver between two walls, narrower than people walk
    if shape.elongation >= 3 * min_elongation and doors >= 2 * min_doors and shape.width >= 2 * min_width:
        return True  # no room is that long and thin: a name in it came with a room merged into it
        # (a room cluttered with furniture drawn as walls measures long and thin too, but has few doors)
    if name and text_role(name) == "name":
        return False
    long_and_thin = shape.elongation >= min_elongation and doors >= min_doors
    busy = shape.elongation >= min_elongation * 0.6 and doors >= 2 * min_doors
    return long_and_thin or busy


def _continues_through(labels: np.ndarray, door, label: int) -> bool:
    """Whether ``label``'s space right beside the door is no wider than the door along its axis:
    walls go on from both ends of the gap, as in a corridor cut across (a room behind a door
    reaches past at least one end)."""
    y0, x0, crop = door.pixels
    h, w = crop.shape
    r = int(round(door.width))
    along_x = w >= h
    dy, dx = (r // 2, r) if along_x else (r, r // 2)
    window = labels[max(0, y0 - dy):y0 + h + dy, max(0, x0 - dx):x0 + w + dx] == label
    ys, xs = np.nonzero(window)
    if not len(ys):
        return False
    return int(np.ptp(xs if along_x else ys)) + 1 <= 1.5 * door.width


def _is_closet_behind(region, door, *, recess: float, rectangular: float) -> bool:
    """Whether ``region`` is a rectangle reaching back from ``door`` (across the door's axis) less
    than ``recess`` times the door's width."""
    _, _, crop = door.pixels
    _, _, w, h = region.bbox
    depth = h if crop.shape[1] >= crop.shape[0] else w
    return depth < recess * door.width and region.area >= rectangular * w * h


def merge_corridor_pieces(labels: np.ndarray, regions: list, doors: list, names: dict, corridors: set, *,
                          ratio: float = 0.75, shapes: dict | None = None, recess: float = 1.0,
                          rectangular: float = 0.85) -> None:
    """Undo false doors across a corridor: join two corridors, or a corridor and an unnamed
    neighbour at most 1.6 times as wide (any width where the neighbour has an entrance to the
    outside: an entrance hall), when the "door" between them is nearly as wide as the narrower (a
    junction or a corridor's end cut off by a gap the segmenter bridged) and the walls on one side
    at least go on from both ends of it. Updates all arguments in place; ``shapes`` (label ->
    :func:`region_shape`, measured on the region's box as here) saves measuring them again.

    A neighbour with no other door, that fills at least ``rectangular`` of its box and reaches back
    from the door less than ``recess`` times the door's width, is a closet behind its front (bifold
    or sliding doors along its long side), not a corridor's end, and stays a room; a doorway's
    pocket between an outlined wall's two faces has a door on each. Tuning sets against no rule:
    R3D train, unet maps, rooms 79.1 -> 80.5 %, doors 76.1 -> 77.6 %, room FP 8.1 % both; CVC-FP's
    training families rooms 71.2 -> 71.7 %, FP 48.2 -> 49.2 %; synthetic seed 5000 unchanged;
    classical's maps of 8 outlined plans room FP 40.0 -> 41.5 %.
    """
    from .rooms import describe_region

    by_label = {r.label: r for r in regions}
    entrances = {r for d in doors if d.kind == "opening" and d.type == "entrance" for r in d.rooms}
    shapes = {} if shapes is None else shapes

    def shape(label):
        if label not in shapes:
            x, y, w, h = by_label[label].bbox
            shapes[label] = region_shape(labels[y:y + h, x:x + w] == label)
        return shapes[label]

    merged = True
    while merged:
        merged = False
        for d in doors:
            if d.kind != "door" or not (set(d.rooms) & corridors):
                continue
            keep = d.rooms[0] if d.rooms[0] in corridors else d.rooms[1]
            other = d.rooms[1] if keep == d.rooms[0] else d.rooms[0]
            name = names[other][0]
            if name and not is_corridor_name(name) and text_role(name) == "name":
                continue
            both = other in corridors
            wider = shape(other).width > 1.6 * shape(keep).width and other not in entrances
            if not both and (d.width < ratio * shape(other).width or wider
                             or not (_continues_through(labels, d, other) or _continues_through(labels, d, keep))):
                continue  # a real door is narrower than the room behind it, and rooms are wider than corridors
            if both and d.width < ratio * min(shape(other).width, shape(keep).width):
                continue
            if not both and sum(other in e.rooms for e in doors) == 1 and \
                    _is_closet_behind(by_label[other], d, recess=recess, rectangular=rectangular):
                continue
            y0, x0, crop = d.pixels
            view = labels[y0:y0 + crop.shape[0], x0:x0 + crop.shape[1]]
            view[crop] = keep
            labels[labels == other] = keep
            doors.remove(d)
            for e in doors:
                e.rooms = tuple(keep if r == other else r for r in e.rooms)
            doors[:] = [e for e in doors if not (e.kind == "door" and e.rooms[0] == e.rooms[1])]
            regions[:] = [r for r in regions if r.label != other]
            by_label[keep] = describe_region(labels, keep)
            regions[[r.label for r in regions].index(keep)] = by_label[keep]
            shapes.pop(keep, None)
            if names[keep][0] is None:
                names[keep] = names[other]
            corridors.discard(other)
            merged = True
            break
