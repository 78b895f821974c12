"""Drawing styles as distributions: every attribute of a plan's look sampled on its own.

``sample_style(rng)`` draws a :class:`DrawStyle` — how walls are drawn (one of
:data:`WALL_FAMILIES`, 1 to 25 px thick, with an outer wall of its own thickness on some plans),
how doors and windows are drawn, the text, the clutter, the paper and the scan — and
``draw_styled`` renders a layout in it with exact truth. ``family=`` fixes the wall family, so a
benchmark can leave one family out of tuning and score it alone. The ``hospital`` and
``residential`` presets keep their own fixed look (:func:`floortopo.synth.render.draw`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely import affinity

from ..classes import DOOR, WALL, WINDOW
from ..errors import UnknownComponentError
from .layout import CorridorNetwork, Layout, Opening
from .render import (FONTS, ONE, SHIFT, Drawing, _block_lines, _furniture, _fx, _layout_rows, _leaf, _margins,
                     _measure, _normal_into, _room_fills, _swing_zone, font, opening_quad, rasterise)

#: how walls are drawn; "hairline" and "faint" are single lines (1-3 px), the rest bands 4-25 px thick
WALL_FAMILIES = ("filled", "grey", "coloured", "hatched", "outline", "outline-fill", "hairline", "faint")
#: how a door is drawn: leaf and arc in a gap, arc only, arc on an unbroken wall line, a plain gap,
#: two leaves, sliding leaves, a coloured mark in the gap
DOOR_LOOKS = ("swing", "arc", "online", "bare", "double", "sliding", "mark")
WINDOW_LOOKS = ("lines", "rectangle", "gap")
TITLES = ("GROUND FLOOR PLAN", "LEVEL 2 - WEST WING", "FIRST FLOOR", "Scale 1:100", "FLOOR PLAN", "NIVEAU 1",
          "PLAN DU REZ DE CHAUSSEE", "Level 04 General Arrangement", "EVACUATION PLAN")


@dataclass(frozen=True)
class DrawStyle:
    """One plan's look. Lengths are px on the drawn plan; colours RGB."""

    family: str  # one of WALL_FAMILIES
    wall: float  # interior wall thickness
    exterior: float | None  # outer wall thickness where it differs
    scale: float  # geometry factor over the presets' ~50 px per metre (0.5-1.8: ~25-90 px/m)
    paper: tuple
    ink: tuple
    wall_colour: tuple  # fill of filled / grey / coloured / outline-fill walls, the line of faint ones
    line: int  # outline and hatch line width
    door_weights: tuple  # over DOOR_LOOKS
    door_colour: tuple  # of "mark" doors
    window: str  # one of WINDOW_LOOKS
    font: str
    text_size: int
    upper: bool  # names in capitals
    rotate: float  # chance a room's text runs vertically
    text_margin: float  # px kept between text and walls (0: text may touch them)
    room_fill: bool
    furniture: float  # chance a room is furnished
    margins: bool  # dimension chains, north arrow, title
    grid: bool  # a column grid with its bubbles
    title_block: bool
    legend: bool
    blur: float  # Gaussian sigma, px (0: none)
    noise: float  # sigma of grey-level noise
    jpeg: int | None  # quality
    skew: float  # degrees
    lighting: float  # depth of an uneven-lighting gradient (0: even)


def sample_style(rng, *, family: str | None = None) -> DrawStyle:
    """A :class:`DrawStyle` with every attribute drawn independently (``family`` fixes the walls)."""
    if family is None:
        family = WALL_FAMILIES[rng.integers(len(WALL_FAMILIES))]
    elif family not in WALL_FAMILIES:
        raise UnknownComponentError("wall family", family, WALL_FAMILIES)
    thin = family in ("hairline", "faint")
    scale = float(np.exp(rng.uniform(np.log(0.5), np.log(1.8))))
    # bands are 4-25 px but no thicker than a real wall (0.45 m; the presets draw ~50 px a metre)
    thickest = max(4.0, 0.45 * 50 * scale)
    wall = float(rng.integers(1, 4)) if thin else \
        float(min(round(thickest), np.round(np.exp(rng.uniform(np.log(4), np.log(25))))))
    if family == "hatched":
        wall = max(wall, 6.0)
    exterior = None
    if rng.random() < 0.45:  # an outer wall of its own thickness: thicker round hairline plans, either way else
        exterior = float(rng.integers(3, 13)) if thin else float(np.clip(round(wall * rng.uniform(0.4, 2.0)), 2, 30))
        exterior = min(exterior, max(thickest, wall) * 1.3)
    grey_paper = rng.random() < 0.15
    paper = tuple(int(v) for v in (np.full(3, rng.integers(205, 240)) if grey_paper else
                                   255 - (rng.integers(0, 22, 3) if rng.random() < 0.4 else np.zeros(3, int))))
    ink = tuple(int(v) for v in rng.integers(0, 60, 3))
    if family == "coloured":
        wall_colour = tuple(int(v) for v in rng.integers(30, 220, 3))
    elif family == "faint":
        wall_colour = (int(rng.integers(90, 190)),) * 3
    elif family == "outline-fill":
        wall_colour = tuple(int(v) for v in rng.integers(150, 235, 3))
    else:
        wall_colour = (int(rng.integers(80, 175)),) * 3 if family == "grey" else ink
    weights = rng.dirichlet(np.ones(len(DOOR_LOOKS)) * 0.6)
    return DrawStyle(
        family=family, wall=wall, exterior=exterior, scale=scale,
        paper=paper, ink=ink, wall_colour=wall_colour, line=int(rng.integers(1, 3)),
        door_weights=tuple(float(w) for w in weights),
        door_colour=tuple(int(v) for v in rng.integers(0, 230, 3)),
        window=WINDOW_LOOKS[rng.integers(len(WINDOW_LOOKS))], font=FONTS[rng.integers(len(FONTS))],
        text_size=int(rng.integers(9, 24)), upper=rng.random() < 0.35, rotate=float(rng.choice([0, 0, 0.15, 0.4])),
        text_margin=float(rng.choice([0.0, 2.0, 4.0, 8.0])), room_fill=rng.random() < 0.3,
        furniture=float(rng.uniform(0, 0.9)), margins=rng.random() < 0.7, grid=rng.random() < 0.25,
        title_block=rng.random() < 0.25, legend=rng.random() < 0.2,
        blur=float(rng.uniform(0.3, 1.5)) if rng.random() < 0.5 else 0.0,
        noise=float(rng.uniform(1, 10)) if rng.random() < 0.5 else 0.0,
        jpeg=int(rng.integers(25, 95)) if rng.random() < 0.5 else None,
        skew=float(rng.uniform(-3, 3)) if rng.random() < 0.35 else 0.0,
        lighting=float(rng.uniform(0.05, 0.25)) if rng.random() < 0.3 else 0.0)


# -- geometry ---------------------------------------------------------------------------------------


def scale_layout(layout: Layout, f: float) -> Layout:
    """``layout`` with every length multiplied by ``f`` (origin top-left); thicknesses included."""

    def sc(p):
        return np.asarray(p, float) * f

    for space in layout.spaces:
        space.polygon = affinity.scale(space.polygon, f, f, origin=(0, 0))
    layout.openings = [Opening(o.kind, sc(o.centre), o.along, o.width * f, o.spaces, o.symbol, o.swing_into)
                       for o in layout.openings]
    net = layout.corridors
    layout.corridors = CorridorNetwork([tuple(sc(p)) for p in net.nodes], [(a, b, w * f) for a, b, w in net.edges])
    layout.width, layout.height = int(round(layout.width * f)), int(round(layout.height * f))
    layout.wall *= f
    if layout.exterior is not None:
        layout.exterior *= f
    return layout


def cut_corner(rng, layout: Layout) -> bool:
    """Take the rooms in one corner of the building away (an L, T or U outline), when every other
    space stays reachable; doors into them go with them. Returns whether it cut."""
    x0, y0, x1, y1 = layout.outline().bounds
    fx, fy = rng.uniform(0.25, 0.45, 2)
    cx = x0 if rng.random() < 0.5 else x1 - fx * (x1 - x0)
    cy = y0 if rng.random() < 0.5 else y1 - fy * (y1 - y0)
    corner = (cx, cy, cx + fx * (x1 - x0), cy + fy * (y1 - y0))
    from shapely.geometry import box

    zone = box(*corner)
    gone = {k for k, s in enumerate(layout.spaces) if s.kind == "room" and zone.contains(s.polygon.centroid)
            and s.polygon.intersection(zone).area > 0.6 * s.polygon.area}
    if not gone or len(gone) > 0.4 * len(layout.spaces):
        return False
    keep = [k for k in range(len(layout.spaces)) if k not in gone]
    new = {old: i for i, old in enumerate(keep)}
    openings = []
    for o in layout.openings:
        if any(s in gone for s in o.spaces):
            continue
        swing = new.get(o.swing_into) if o.swing_into is not None else None
        openings.append(Opening(o.kind, o.centre, o.along, o.width, tuple(new[s] for s in o.spaces), o.symbol, swing))
    trial = Layout(layout.width, layout.height, layout.wall, [layout.spaces[k] for k in keep], layout.corridors,
                   openings, [new[k] for k in layout.railings if k in new], layout.exterior)
    if not trial.all_reachable():
        return False
    layout.spaces, layout.openings, layout.railings = trial.spaces, trial.openings, trial.railings
    return True


# -- drawing ----------------------------------------------------------------------------------------


def draw_styled(layout: Layout, rng, style: DrawStyle) -> Drawing:
    """Render ``layout`` in ``style``; the returned masks are the truth of the returned picture.

    Door looks are drawn per door from ``style.door_weights`` and written back into each opening's
    ``symbol``, so the truth map says how every door was drawn."""
    for op in layout.openings:
        if op.kind == "door":
            op.symbol = DOOR_LOOKS[rng.choice(len(DOOR_LOOKS), p=style.door_weights)]
        elif op.kind == "entrance" and op.symbol == "bare" and rng.random() < 0.5:
            op.symbol = "mark"
    mask, labels = rasterise(layout)
    img = np.empty(mask.shape + (3,), np.uint8)
    img[:] = style.paper
    if style.room_fill:
        _room_fills(img, labels, layout, rng)
    online = _online_doors(mask, layout)
    _walls(img, (mask == WALL) | online, style, rng)
    blocked = [z for z in (_swing_zone(op, layout) for op in layout.openings if op.kind != "window") if z is not None]
    for op in layout.openings:
        _opening(img, op, layout, style)
    # one scale for every printed length: about 50 px a metre at the presets' size, a little off
    drawing = Drawing(img, mask, labels, px_per_m=float(50 * style.scale * rng.uniform(0.9, 1.1)))
    _texts(drawing, layout, style, rng, blocked)
    from shapely.geometry import box

    taken = blocked + [box(*b).buffer(4) for b in drawing.text_boxes.values()]
    if style.furniture > 0:
        _furniture(img, layout, style.ink, rng, taken, density=style.furniture)
    _lifts(img, layout, style)
    if style.margins:
        _margins(img, layout, style.ink, rng, px_per_m=drawing.px_per_m)
    if style.grid:
        _column_grid(img, layout, style, rng)
    if style.title_block:
        _title_block(img, style, rng)
    if style.legend:
        _legend(img, style, rng)
    return drawing


def _online_doors(mask: np.ndarray, layout: Layout) -> np.ndarray:
    """Pixels of the doors drawn on an unbroken wall line: the wall is drawn through them."""
    import cv2

    out = np.zeros(mask.shape, np.uint8)
    for op in layout.openings:
        if op.symbol == "online":
            cv2.fillPoly(out, [_fx(opening_quad(op, layout.thickness_of(op)))], 1, cv2.LINE_8, SHIFT)
    return (out > 0) & (mask == DOOR)


def _walls(img, wall: np.ndarray, style: DrawStyle, rng) -> None:
    import cv2

    fam = style.family
    k = 2 * style.line + 1
    edge = wall & ~cv2.erode(wall.astype(np.uint8), np.ones((k, k), np.uint8)).astype(bool)
    if fam in ("filled", "grey", "coloured", "hairline"):
        img[wall] = style.wall_colour
        if fam == "grey" and rng.random() < 0.6:
            img[edge] = style.ink
    elif fam == "hatched":
        yy, xx = np.indices(wall.shape)
        period = int(rng.integers(4, 9))
        img[wall & ((xx + (yy if rng.random() < 0.5 else -yy)) % period < style.line)] = style.ink
        img[edge] = style.ink
    elif fam in ("outline", "outline-fill"):
        if fam == "outline-fill":
            img[wall] = style.wall_colour
        img[edge] = style.ink
    else:  # faint: anti-aliased pale lines
        alpha = cv2.GaussianBlur(wall.astype(np.float32), (0, 0), 0.6)
        alpha = np.clip(alpha * 1.6, 0, 1)[..., None]
        img[:] = np.round(img * (1 - alpha) + np.asarray(style.wall_colour, np.float32) * alpha).astype(np.uint8)


def _opening(img, op: Opening, layout: Layout, style: DrawStyle) -> None:
    import cv2

    t = layout.thickness_of(op)
    line = max(1, int(t // 5))
    ink = style.ink
    n = _normal_into(op, layout)
    u, w = op.along, op.width
    face = op.centre + n * t / 2
    if op.kind == "window":
        if style.window == "gap":
            return
        quad = opening_quad(op, max(1.0, t - 1))
        cv2.polylines(img, [_fx(quad)], True, ink, 1, cv2.LINE_AA, SHIFT)
        if style.window == "lines":
            for off in ((0,) if t < 8 else (-t / 6, t / 6)):
                p, q = op.centre - u * w / 2 + n * off, op.centre + u * w / 2 + n * off
                cv2.line(img, tuple(_fx(p)), tuple(_fx(q)), ink, 1, cv2.LINE_AA, SHIFT)
        return
    sym = op.symbol
    if sym == "swing":
        _leaf(img, face - u * w / 2, u, n, w, ink, line)
    elif sym in ("arc", "online"):
        _arc(img, face - u * w / 2, u, n, w, ink)
        if sym == "online" and t > 3:  # a leaf line too where the wall is thick enough to show it apart
            tip = face - u * w / 2 + n * w
            cv2.line(img, tuple(_fx(face - u * w / 2)), tuple(_fx(tip)), ink, 1, cv2.LINE_AA, SHIFT)
    elif sym == "double":
        _leaf(img, face - u * w / 2, u, n, w / 2, ink, line)
        _leaf(img, face + u * w / 2, -u, n, w / 2, ink, line)
    elif sym == "sliding":
        for sign in (-1, 1):
            start = op.centre - u * w / 2 * sign
            p, q = start + n * sign * t / 5, start + u * sign * w * 0.55 + n * sign * t / 5
            cv2.line(img, tuple(_fx(p)), tuple(_fx(q)), ink, max(1, int(t // 4)), cv2.LINE_AA, SHIFT)
    elif sym == "mark":
        quad = opening_quad(Opening(op.kind, op.centre, u, w * 0.8, op.spaces), max(2.0, t * 0.6))
        cv2.fillPoly(img, [_fx(quad)], style.door_colour, cv2.LINE_AA, SHIFT)


def _arc(img, hinge, u, n, radius, ink) -> None:
    """A swing arc of a door with no leaf drawn: a quarter circle from the jamb to the open leaf."""
    import cv2

    a_n = np.degrees(np.arctan2(n[1], n[0]))
    a_u = np.degrees(np.arctan2(u[1], u[0]))
    start = a_n if abs((a_u - a_n) % 360 - 90) < 1 else a_u
    axes = (int(radius * ONE), int(radius * ONE))
    cv2.ellipse(img, tuple(_fx(hinge)), axes, 0, start, start + 90, ink, 1, cv2.LINE_AA, SHIFT)


def _texts(drawing: Drawing, layout: Layout, style: DrawStyle, rng, blocked) -> None:
    """Room text in the style's font, size and case; some blocks run vertically."""
    from PIL import Image, ImageDraw
    from shapely.geometry import box

    pil = Image.fromarray(drawing.image)
    from shapely.geometry import box as rect

    from .render import _dimension_text

    placed = []
    px_per_m = drawing.px_per_m
    units = ("metric", "imperial")[rng.integers(2)]
    for k, space in enumerate(layout.spaces):
        if style.upper:
            space.name_lines = [t.upper() for t in space.name_lines]
        if space.kind == "room" and rng.random() < 0.4 and space.name_lines:
            # room sizes are printed as measured inside the walls, as estate agents and architects do
            ys, xs = np.nonzero(drawing.labels == k + 1)
            if xs.size:
                inside = rect(xs.min(), ys.min(), xs.max() + 1, ys.max() + 1)
                space.extra_lines = [_dimension_text(inside, px_per_m, units, rng)]
        lines = _block_lines(space)
        if not lines:
            continue
        vertical = rng.random() < style.rotate
        spot = _place(space, lines, layout, style, vertical, blocked + placed, rng)
        if spot is None:
            space.name_lines, space.number, space.extra_lines = [], None, []
            continue
        rows, (left, top), (width, height), name_box = spot
        block = Image.new("L", (int(np.ceil(width)) + 2, int(np.ceil(height)) + 2), 0)
        pen = ImageDraw.Draw(block)
        for text, size, (rx, ry) in rows:
            pen.text((rx + 1, ry + 1), text, fill=255, font=font(style.font, size))
        if vertical:
            block = block.transpose(Image.Transpose.ROTATE_90)
        ox, oy = int(round(left)), int(round(top))
        pil.paste(Image.new("RGB", block.size, style.ink), (ox, oy), block)
        bw, bh = block.size
        block_box = (ox, oy, ox + bw, oy + bh)
        drawing.name_boxes[k] = _rotated_box(name_box, (ox, oy), (width, height), vertical)
        drawing.text_boxes[k] = block_box
        nb = drawing.name_boxes[k]
        drawing.anchors[k] = ((nb[0] + nb[2]) / 2, (nb[1] + nb[3]) / 2)
        placed.append(box(*block_box).buffer(6))
    drawing.image[:] = np.asarray(pil)


def _place(space, lines, layout, style, vertical, blocked, rng):
    """Rows of the text block, its top-left corner on the plan, its unrotated size and the name box
    within it; None when no size from the style's down to 8 px fits."""
    from shapely.geometry import box
    from shapely.ops import polylabel

    inner = space.polygon.buffer(-(layout.wall / 2 + style.text_margin), join_style="mitre")
    if inner.is_empty:
        return None
    part = inner if inner.geom_type == "Polygon" else max(inner.geoms, key=lambda g: g.area)
    try:
        centre = np.array(polylabel(part, 2).coords[0])
    except Exception:
        centre = np.array(part.centroid.coords[0])
    size = style.text_size + int(rng.integers(-2, 3))
    while size >= 8:
        rows, width, height = _measure(lines, style.font, size)
        w, h = (height, width) if vertical else (width, height)
        for dx, dy in [(0, 0)] + [tuple(rng.uniform(-0.3, 0.3, 2)) for _ in range(8)]:
            cx, cy = centre + np.array([dx * w, dy * h * 2])
            block = box(cx - w / 2 - 1, cy - h / 2 - 1, cx + w / 2 + 1, cy + h / 2 + 1)
            if inner.contains(block) and not any(block.intersects(b) for b in blocked):
                _, out, name = _layout_rows(rows, 0, 0, width)
                return out, (cx - w / 2 - 1, cy - h / 2 - 1), (width, height), name
        size -= 2
    return None


def _rotated_box(name_box, origin, size, vertical):
    """The name's box on the plan: ``name_box`` is in the unrotated block (1 px frame), rotated 90
    degrees counter-clockwise with the block when ``vertical``."""
    x0, y0, x1, y1 = (v + 1 for v in name_box)
    ox, oy = origin
    if not vertical:
        return (ox + x0, oy + y0, ox + x1, oy + y1)
    width = size[0] + 2  # the unrotated block's width: its x becomes the rotated block's y, flipped
    return (ox + y0, oy + width - x1, ox + y1, oy + width - x0)


def _lifts(img, layout: Layout, style: DrawStyle) -> None:
    """A lift car (a box with its diagonals) in rooms of type ``lift``."""
    import cv2

    for space in layout.spaces:
        if space.type != "lift":
            continue
        inner = space.polygon.buffer(-(layout.wall / 2 + 6), join_style="mitre")
        if inner.is_empty or inner.geom_type != "Polygon":
            continue
        x0, y0, x1, y1 = inner.bounds
        s = min(x1 - x0, y1 - y0) * 0.45
        corners = [(x1 - s, y1 - s), (x1, y1)]
        cv2.rectangle(img, tuple(_fx(corners[0])), tuple(_fx(corners[1])), style.ink, 1, cv2.LINE_AA, SHIFT)
        cv2.line(img, tuple(_fx(corners[0])), tuple(_fx(corners[1])), style.ink, 1, cv2.LINE_AA, SHIFT)
        cv2.line(img, tuple(_fx((x1 - s, y1))), tuple(_fx((x1, y1 - s))), style.ink, 1, cv2.LINE_AA, SHIFT)


def _column_grid(img, layout: Layout, style: DrawStyle, rng) -> None:
    """Dash-dot grid lines across the building with lettered and numbered bubbles outside it."""
    import cv2
    from PIL import Image, ImageDraw

    x0, y0, x1, y1 = layout.outline().bounds
    step = float(rng.uniform(180, 320)) * max(0.5, layout.width / 1200)
    grey = tuple(int(v + (255 - v) * 0.5) for v in style.ink)
    h, w = img.shape[:2]
    xs = np.arange(x0, x1 + 1, step)
    ys = np.arange(y0, y1 + 1, step)
    for x in xs:
        for y in np.arange(max(0, y0 - 30), min(h, y1 + 30), 14):
            cv2.line(img, (int(x), int(y)), (int(x), int(y + 8)), grey, 1, cv2.LINE_AA)
    for y in ys:
        for x in np.arange(max(0, x0 - 30), min(w, x1 + 30), 14):
            cv2.line(img, (int(x), int(y)), (int(x + 8), int(y)), grey, 1, cv2.LINE_AA)
    pil = Image.fromarray(img)
    pen = ImageDraw.Draw(pil)
    small = font(FONTS[0], 10)
    for i, x in enumerate(xs):
        if y0 > 45:
            pen.ellipse([x - 9, y0 - 44, x + 9, y0 - 26], outline=style.ink)
            pen.text((x - 4, y0 - 41), chr(65 + i % 26), fill=style.ink, font=small)
    for i, y in enumerate(ys):
        if x0 > 45:
            pen.ellipse([x0 - 44, y - 9, x0 - 26, y + 9], outline=style.ink)
            pen.text((x0 - 39, y - 6), str(i + 1), fill=style.ink, font=small)
    img[:] = np.asarray(pil)


def _title_block(img, style: DrawStyle, rng) -> None:
    """A title block in the bottom-right corner: a framed table of drawing data."""
    from PIL import Image, ImageDraw

    h, w = img.shape[:2]
    bw, bh = min(260, w // 4), min(90, h // 8)
    x0, y0 = w - bw - 6, h - bh - 6
    pil = Image.fromarray(img)
    pen = ImageDraw.Draw(pil)
    pen.rectangle([x0, y0, x0 + bw, y0 + bh], outline=style.ink, width=2)
    rows = [TITLES[rng.integers(len(TITLES))], f"DWG No. A-{rng.integers(100, 999)}", f"REV {chr(65 + rng.integers(6))}"]
    for i, text in enumerate(rows):
        y = y0 + 4 + i * bh // 3
        if i:
            pen.line([(x0, y - 3), (x0 + bw, y - 3)], fill=style.ink, width=1)
        pen.text((x0 + 6, y), text, fill=style.ink, font=font(FONTS[0], max(8, bh // 5)))
    img[:] = np.asarray(pil)


def _legend(img, style: DrawStyle, rng) -> None:
    """A small legend in the top-left corner: symbols with their meaning."""
    from PIL import Image, ImageDraw

    pil = Image.fromarray(img)
    pen = ImageDraw.Draw(pil)
    small = font(FONTS[0], 10)
    entries = ["Fire exit", "Extinguisher", "Lift", "Stairs", "WC"]
    for i, text in enumerate(entries[:int(rng.integers(2, 6))]):
        y = 8 + 16 * i
        pen.rectangle([8, y, 20, y + 10], outline=style.ink, fill=tuple(int(v) for v in rng.integers(0, 255, 3)))
        pen.text((26, y - 1), text, fill=style.ink, font=small)
    img[:] = np.asarray(pil)


def scan(image: np.ndarray, mask: np.ndarray, labels: np.ndarray, style: DrawStyle, rng):
    """Scan and print effects of ``style``: skew, uneven lighting, blur, noise, JPEG. Returns (image,
    mask, labels, matrix) like :func:`floortopo.synth.effects.degrade`."""
    import cv2

    from .effects import warp

    matrix = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    if style.skew:
        image, mask, labels, matrix = warp(image, mask, labels, style.skew)
    img = image.astype(np.float32)
    if style.lighting:
        h, w = mask.shape
        gy, gx = np.mgrid[0:h, 0:w].astype(np.float32)
        a = rng.uniform(0, 2 * np.pi)
        ramp = (np.cos(a) * gx / w + np.sin(a) * gy / h)
        ramp = (ramp - ramp.min()) / max(float(np.ptp(ramp)), 1e-6)
        img *= (1 - style.lighting * ramp)[..., None]
    if style.blur:
        img = cv2.GaussianBlur(img, (0, 0), style.blur)
    if style.noise:
        img += rng.normal(0, style.noise, img.shape).astype(np.float32)
    img = np.clip(img, 0, 255).round().astype(np.uint8)
    if style.jpeg:
        ok, buf = cv2.imencode(".jpg", img[:, :, ::-1], [cv2.IMWRITE_JPEG_QUALITY, style.jpeg])
        img = np.ascontiguousarray(cv2.imdecode(buf, cv2.IMREAD_COLOR)[:, :, ::-1])
    return img, mask, labels, matrix
