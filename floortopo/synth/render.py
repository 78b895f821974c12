"""Drawing a layout: exact masks first, then a picture in one of many drawing styles."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
from shapely import ops
from shapely.geometry import Polygon, box

from ..classes import DOOR, WALL, WINDOW
from .layout import Layout, Opening

FONT_DIR = Path(__file__).parent / "fonts"
FONTS = ("DejaVuSans.ttf", "DejaVuSans-Bold.ttf", "DejaVuSerif.ttf", "DejaVuSansMono.ttf",
         "DejaVuSansCondensed.ttf", "DejaVuSerif-Italic.ttf")
WALL_STYLES = ("solid", "solid", "grey", "hatched", "outline", "coloured")
SHIFT = 4  # cv2 fixed-point bits: coordinates are drawn at 1/16 px
ONE = 1 << SHIFT


@dataclass
class Drawing:
    image: np.ndarray  # (H, W, 3) uint8 RGB
    mask: np.ndarray  # (H, W) uint8 classes
    labels: np.ndarray  # (H, W) int32, space index + 1 on free pixels
    name_boxes: dict = field(default_factory=dict)  # space index -> (x0, y0, x1, y1) of its name lines
    anchors: dict = field(default_factory=dict)  # space index -> (x, y) where the name is centred
    text_boxes: dict = field(default_factory=dict)  # space index -> box of all its text lines
    px_per_m: float | None = None  # the scale printed dimensions were computed at, where any were


def _fx(points) -> np.ndarray:
    return np.round(np.asarray(points, float) * ONE).astype(np.int32)


@lru_cache(maxsize=64)
def font(name: str, size: int):
    from PIL import ImageFont

    return ImageFont.truetype(str(FONT_DIR / name), size)


def rasterise(layout: Layout) -> tuple[np.ndarray, np.ndarray]:
    """Class mask and space labels; openings replace the wall pixels they cover."""
    import cv2

    shape = (layout.height, layout.width)
    labels = np.zeros(shape, np.int32)
    wall = np.zeros(shape, np.uint8)
    bands = []
    for k, space in enumerate(layout.spaces):
        cv2.fillPoly(labels, [_fx(space.polygon.exterior.coords)], k + 1, cv2.LINE_8, SHIFT)
        thickness = max(2, layout.wall // 3) if k in layout.railings else layout.wall
        bands.append(_ring_band(space.polygon, thickness))
    if layout.exterior is None:
        for band in bands:
            _fill(wall, band, 1)
    else:  # interior walls stop where the outer wall, of its own thickness, begins
        outline = layout.outline()
        inner = outline.buffer(-layout.exterior / 2 + 0.5, join_style="mitre")
        _fill(wall, ops.unary_union(bands).intersection(inner), 1)
        for ring in [outline.exterior, *outline.interiors] if outline.geom_type == "Polygon" else \
                [r for g in outline.geoms for r in (g.exterior, *g.interiors)]:
            _fill(wall, ring.buffer(layout.exterior / 2, cap_style="square", join_style="mitre"), 1)
    mask = np.where(wall > 0, WALL, 0).astype(np.uint8)
    for op in layout.openings:
        quad = np.zeros(shape, np.uint8)
        cv2.fillPoly(quad, [_fx(opening_quad(op, layout.thickness_of(op)))], 1, cv2.LINE_8, SHIFT)
        cls = WINDOW if op.kind == "window" else DOOR
        mask[(quad > 0) & (wall > 0)] = cls
        depth = layout.min_door_depth
        if depth and layout.thickness_of(op) < depth:
            # a hairline wall's opening is a 1 px line: label a band across it as deep as ``depth``
            band = np.zeros(shape, np.uint8)
            cv2.fillPoly(band, [_fx(opening_quad(op, depth - 4))], 1, cv2.LINE_8, SHIFT)
            mask[(band > 0) & (mask == 0)] = cls
    labels[mask > 0] = 0
    return mask, labels


def _ring_band(poly: Polygon, thickness: float):
    return poly.exterior.buffer(thickness / 2, cap_style="square", join_style="mitre")


def _fill(canvas: np.ndarray, geom, value) -> None:
    import cv2

    for part in getattr(geom, "geoms", [geom]):
        if part.geom_type != "Polygon":  # slivers of an intersection
            continue
        rings = [_fx(part.exterior.coords)] + [_fx(r.coords) for r in part.interiors]
        cv2.fillPoly(canvas, rings, value, cv2.LINE_8, SHIFT)


def opening_quad(op: Opening, wall: int) -> np.ndarray:
    n = np.array([-op.along[1], op.along[0]])
    a, h = op.along * op.width / 2, n * (wall / 2 + 2)
    c = op.centre
    return np.array([c - a - h, c + a - h, c + a + h, c - a + h])


def draw(layout: Layout, rng) -> Drawing:
    """Render ``layout``; the returned masks are the truth of the returned picture."""

    mask, labels = rasterise(layout)
    paper = np.array([255, 255, 255]) - (rng.integers(0, 18, 3) if rng.random() < 0.4 else 0)
    ink = tuple(int(v) for v in rng.integers(0, 50, 3))
    img = np.empty(mask.shape + (3,), np.uint8)
    img[:] = paper
    if rng.random() < 0.3:
        _room_fills(img, labels, layout, rng)
    _walls(img, mask == WALL, ink, rng)
    blocked = [_swing_zone(op, layout) for op in layout.openings if op.kind != "window"]
    blocked = [z for z in blocked if z is not None]
    for op in layout.openings:
        _opening_symbol(img, op, layout, ink, paper, rng)
    drawing = Drawing(img, mask, labels)
    _texts(drawing, layout, ink, rng, blocked)
    taken = blocked + [box(*b).buffer(4) for b in drawing.text_boxes.values()]
    _furniture(img, layout, ink, rng, taken)
    _margins(img, layout, ink, rng)
    return drawing


# -- walls, doors, windows ------------------------------------------------------------------------


def _room_fills(img, labels, layout, rng) -> None:
    tints = {}
    for k, space in enumerate(layout.spaces):
        key = space.type
        if key not in tints:
            tints[key] = rng.integers(200, 250, 3)
        img[labels == k + 1] = tints[key]


def _walls(img, wall: np.ndarray, ink, rng) -> None:
    import cv2

    style = WALL_STYLES[rng.integers(len(WALL_STYLES))]
    edge = wall & ~cv2.erode(wall.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    if style == "solid":
        img[wall] = ink
    elif style == "grey":
        img[wall] = int(rng.integers(90, 170))
        img[edge] = ink
    elif style == "coloured":
        img[wall] = rng.integers(40, 200, 3) * np.array([1, 0.6, 0.5])[rng.permutation(3)]
    elif style == "hatched":
        yy, xx = np.indices(wall.shape)
        period = int(rng.integers(4, 8))
        img[wall & ((xx + yy) % period < 2)] = ink
        img[edge] = ink
    else:  # outline only
        img[edge] = ink


def _normal_into(op: Opening, layout: Layout) -> np.ndarray:
    from shapely.geometry import Point

    n = np.array([-op.along[1], op.along[0]])
    target = op.swing_into if op.swing_into is not None else op.spaces[0]
    probe = Point(*(op.centre + n * (layout.wall / 2 + 6)))
    return n if layout.spaces[target].polygon.contains(probe) else -n


def _swing_zone(op: Opening, layout: Layout):
    n = _normal_into(op, layout)
    face = op.centre + n * layout.wall / 2
    a = op.along * op.width / 2
    pts = [face - a, face + a, face + a + n * op.width, face - a + n * op.width]
    return Polygon(pts).buffer(3)


def _opening_symbol(img, op: Opening, layout: Layout, ink, paper, rng) -> None:
    import cv2

    line = max(1, layout.wall // 5)
    n = _normal_into(op, layout)
    u, w, t = op.along, op.width, layout.wall
    face = op.centre + n * t / 2
    if op.kind == "window":
        quad = opening_quad(op, t - 1)
        cv2.polylines(img, [_fx(quad)], True, ink, 1, cv2.LINE_AA, SHIFT)
        for off in ((0,) if t < 8 else (-t / 6, t / 6)):
            p, q = op.centre - u * w / 2 + n * off, op.centre + u * w / 2 + n * off
            cv2.line(img, tuple(_fx(p)), tuple(_fx(q)), ink, 1, cv2.LINE_AA, SHIFT)
        return
    if op.symbol == "swing":
        _leaf(img, face - u * w / 2, u, n, w, ink, line)
    elif op.symbol == "double":
        _leaf(img, face - u * w / 2, u, n, w / 2, ink, line)
        _leaf(img, face + u * w / 2, -u, n, w / 2, ink, line)
    elif op.symbol == "sliding":
        for sign in (-1, 1):
            start = op.centre - u * w / 2 * sign
            p, q = start + n * sign * t / 5, start + u * sign * w * 0.55 + n * sign * t / 5
            cv2.line(img, tuple(_fx(p)), tuple(_fx(q)), ink, max(2, t // 4), cv2.LINE_AA, SHIFT)


def _leaf(img, hinge, u, n, radius, ink, line) -> None:
    """A door leaf standing open at 90 degrees, and its swing arc back to the jamb."""
    import cv2

    tip = hinge + n * radius
    cv2.line(img, tuple(_fx(hinge)), tuple(_fx(tip)), ink, line + 1, cv2.LINE_AA, SHIFT)
    a_n = np.degrees(np.arctan2(n[1], n[0]))
    a_u = np.degrees(np.arctan2(u[1], u[0]))
    start = a_n if (a_u - a_n) % 360 == 90 or abs((a_u - a_n) % 360 - 90) < 1 else a_u
    axes = (int(radius * ONE), int(radius * ONE))
    cv2.ellipse(img, tuple(_fx(hinge)), axes, 0, start, start + 90, ink, 1, cv2.LINE_AA, SHIFT)


# -- text ------------------------------------------------------------------------------------------


def _texts(drawing: Drawing, layout: Layout, ink, rng, blocked) -> None:
    from PIL import Image, ImageDraw

    pil = Image.fromarray(drawing.image)
    pen = ImageDraw.Draw(pil)
    face = FONTS[rng.integers(len(FONTS))]
    base = int(rng.integers(12, 20))
    units = ("metric", "imperial", None)[rng.integers(3)]
    scale = rng.uniform(40, 60)  # px per metre, for dimension text
    drawing.px_per_m = scale
    placed = []
    for k, space in enumerate(layout.spaces):
        if space.kind == "room" and units and rng.random() < 0.6 and space.name_lines:
            space.extra_lines = [_dimension_text(space.polygon, scale, units, rng)]
        lines = _block_lines(space)
        if not lines:
            continue
        spot = _place_block(space, lines, layout, face, base, blocked + placed, rng)
        if spot is None:
            space.name_lines, space.number, space.extra_lines = [], None, []
            continue
        _, rows, name_box, block_box = spot
        for text, size, (rx, ry) in rows:
            pen.text((rx, ry), text, fill=ink, font=font(face, size))
        drawing.name_boxes[k] = name_box
        drawing.text_boxes[k] = block_box
        drawing.anchors[k] = ((name_box[0] + name_box[2]) / 2, (name_box[1] + name_box[3]) / 2)
        placed.append(box(*block_box).buffer(6))
    drawing.image[:] = np.asarray(pil)


def _block_lines(space) -> list:
    """(text, relative size, role) of each line: room number, name lines, dimensions."""
    lines = []
    if space.number:
        lines.append((space.number, 0.8, "number"))
    lines += [(t, 1.0, "name") for t in space.name_lines]
    lines += [(t, 0.75, "extra") for t in space.extra_lines]
    return lines


def _place_block(space, lines, layout, face, base, blocked, rng):
    inner = space.polygon.buffer(-(layout.wall / 2 + 4), join_style="mitre")
    if inner.is_empty:
        return None
    from shapely.ops import polylabel

    size = base + int(rng.integers(-2, 3))
    while size >= 9:
        rows, width, height = _measure(lines, face, size)
        try:
            centre = np.array(polylabel(inner if inner.geom_type == "Polygon" else
                                        max(inner.geoms, key=lambda g: g.area), 2).coords[0])
        except Exception:
            centre = np.array(inner.centroid.coords[0])
        for dx, dy in [(0, 0)] + [tuple(rng.uniform(-0.3, 0.3, 2)) for _ in range(8)]:
            cx, cy = centre + np.array([dx * width, dy * height * 2])
            block = box(cx - width / 2, cy - height / 2, cx + width / 2, cy + height / 2)
            if inner.contains(block) and not any(block.intersects(b) for b in blocked):
                return _layout_rows(rows, cx - width / 2, cy - height / 2, width) + (block.bounds,)
        size -= 2
    return None


def _measure(lines, face, size):
    rows, width, height = [], 0, 0
    for text, rel, role in lines:
        s = max(8, int(round(size * rel)))
        x0, y0, x1, y1 = font(face, s).getbbox(text)
        rows.append((text, s, role, x0, y0, x1 - x0, y1 - y0))
        width = max(width, x1 - x0)
        height += (y1 - y0) + max(2, s // 4)
    return rows, width, height


def _layout_rows(rows, left, top, width):
    """Centred rows; returns (origin, [(text, size, (x, y))], name box)."""
    out, y, name = [], top, None
    for text, size, role, ox, oy, w, h in rows:
        x = left + (width - w) / 2
        out.append((text, size, (x - ox, y - oy)))
        if role == "name":
            nb = (x, y, x + w, y + h)
            name = nb if name is None else (min(name[0], nb[0]), name[1], max(name[2], nb[2]), nb[3])
        y += h + max(2, size // 4)
    if name is None:  # a number alone
        name = (left, top, left + width, y)
    return (left, top), out, name


def _dimension_text(poly, scale, units, rng) -> str:
    x0, y0, x1, y1 = poly.bounds
    a, b = (x1 - x0) / scale, (y1 - y0) / scale
    if units == "metric":
        if rng.random() < 0.25:
            return f"{a * b:.1f} m2"
        return f"{a:.2f} x {b:.2f}m"
    fa, fb = a * 3.28084, b * 3.28084
    if rng.random() < 0.25:
        return f"{fa * fb:.0f} sq ft"
    return f"{int(fa)}'{int(fa % 1 * 12)}\" x {int(fb)}'{int(fb % 1 * 12)}\""


# -- furniture and margins --------------------------------------------------------------------------


def _furniture(img, layout: Layout, ink, rng, taken, *, density: float = 0.75) -> None:
    """Furniture in about ``density`` of the rooms, stair treads in stairs."""
    for k, space in enumerate(layout.spaces):
        if space.kind != "room" or k in layout.railings or rng.random() < 1 - density:
            continue
        inner = space.polygon.buffer(-(layout.wall / 2 + 5), join_style="mitre")
        if inner.is_empty or inner.geom_type != "Polygon":
            continue
        if space.type == "stairs":
            _stairs(img, inner, ink, rng, taken)
            continue
        x0, y0, x1, y1 = inner.bounds
        for _ in range(int(rng.integers(1, 4))):
            w, h = rng.integers(14, 50, 2)
            if w >= x1 - x0 or h >= y1 - y0:
                continue
            px, py = rng.uniform(x0, x1 - w), rng.uniform(y0, y1 - h)
            item = box(px, py, px + w, py + h)
            if not inner.contains(item) or any(item.intersects(t) for t in taken):
                continue
            taken.append(item.buffer(3))
            _item(img, (px, py, px + w, py + h), ink, rng)


def _item(img, b, ink, rng) -> None:
    import cv2

    x0, y0, x1, y1 = b
    kind = rng.integers(4)
    grey = tuple(int(v + (255 - v) * 0.35) for v in ink)
    if kind == 0:  # bed or desk
        cv2.rectangle(img, tuple(_fx((x0, y0))), tuple(_fx((x1, y1))), grey, 1, cv2.LINE_AA, SHIFT)
        cv2.line(img, tuple(_fx((x0, y0 + (y1 - y0) * 0.25))), tuple(_fx((x1, y0 + (y1 - y0) * 0.25))), grey, 1,
                 cv2.LINE_AA, SHIFT)
    elif kind == 1:  # round table or sink
        c = ((x0 + x1) / 2, (y0 + y1) / 2)
        r = min(x1 - x0, y1 - y0) / 2
        cv2.circle(img, tuple(_fx(c)), int(r * ONE), grey, 1, cv2.LINE_AA, SHIFT)
    elif kind == 2:  # toilet
        c = ((x0 + x1) / 2, (y0 + y1) * 0.5)
        axes = (int((x1 - x0) / 2 * ONE), int((y1 - y0) / 3 * ONE))
        cv2.ellipse(img, tuple(_fx(c)), axes, 0, 0, 360, grey, 1, cv2.LINE_AA, SHIFT)
        cv2.rectangle(img, tuple(_fx((x0, y0))), tuple(_fx((x1, y0 + (y1 - y0) / 5))), grey, 1, cv2.LINE_AA, SHIFT)
    else:  # sofa / counter
        cv2.rectangle(img, tuple(_fx((x0, y0))), tuple(_fx((x1, y1))), grey, 1, cv2.LINE_AA, SHIFT)
        cv2.rectangle(img, tuple(_fx((x0 + 4, y0 + 4))), tuple(_fx((x1 - 4, y1 - 4))), grey, 1, cv2.LINE_AA, SHIFT)


def _stairs(img, inner, ink, rng, taken) -> None:
    import cv2

    x0, y0, x1, y1 = inner.bounds
    flight = box(x0 + 4, y0 + 4, x1 - 4, y0 + (y1 - y0) * 0.45)
    if any(flight.intersects(t) for t in taken):
        flight = box(x0 + 4, y0 + (y1 - y0) * 0.55, x1 - 4, y1 - 4)
        if any(flight.intersects(t) for t in taken):
            return
    fx0, fy0, fx1, fy1 = flight.bounds
    step = float(rng.integers(7, 12))
    x = fx0
    while x <= fx1:
        cv2.line(img, tuple(_fx((x, fy0))), tuple(_fx((x, fy1))), ink, 1, cv2.LINE_AA, SHIFT)
        x += step
    cv2.line(img, tuple(_fx((fx0, (fy0 + fy1) / 2))), tuple(_fx((fx1, (fy0 + fy1) / 2))), ink, 1, cv2.LINE_AA, SHIFT)
    taken.append(flight)


def _margins(img, layout: Layout, ink, rng, *, px_per_m: float = 50.0) -> None:
    """Dimension lines (labelled in metres at ``px_per_m``), a north arrow and a title outside the building."""
    from PIL import Image, ImageDraw

    x0, y0, x1, y1 = ops.unary_union([s.polygon for s in layout.spaces]).bounds
    small = font(FONTS[0], 10)
    pil = Image.fromarray(img)
    pen = ImageDraw.Draw(pil)
    if rng.random() < 0.6 and y0 > 40:
        y = y0 - 24
        ticks = sorted({round(s.polygon.bounds[0]) for s in layout.spaces} | {round(x1)})
        ticks = [t for t in ticks if t >= x0 - 1]
        pen.line([(x0, y), (x1, y)], fill=ink, width=1)
        for a, b in zip(ticks, ticks[1:]):
            pen.line([(a, y - 5), (a, y + 5)], fill=ink, width=1)
            if b - a > 40:
                pen.text(((a + b) / 2 - 12, y - 16), f"{(b - a) / px_per_m:.2f}", fill=ink, font=small)
        pen.line([(ticks[-1], y - 5), (ticks[-1], y + 5)], fill=ink, width=1)
    if rng.random() < 0.6 and x1 + 45 < layout.width:
        cx, cy = layout.width - 30, 30
        pen.ellipse([cx - 14, cy - 14, cx + 14, cy + 14], outline=ink, width=1)
        pen.polygon([(cx, cy - 12), (cx - 5, cy + 6), (cx + 5, cy + 6)], fill=ink)
        pen.text((cx - 4, cy + 14), "N", fill=ink, font=small)
    if rng.random() < 0.7 and layout.height - y1 > 24:
        title = ["GROUND FLOOR PLAN", "LEVEL 2 - WEST WING", "FIRST FLOOR", "Scale 1:100", "FLOOR PLAN"]
        f = font(FONTS[int(rng.integers(len(FONTS)))], int(rng.integers(12, 18)))
        pen.text((x0, y1 + 6), title[rng.integers(len(title))], fill=ink, font=f)
    img[:] = np.asarray(pil)
