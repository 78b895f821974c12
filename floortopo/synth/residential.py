"""Residential layouts like R3D: a hall, irregular partitions, angled walls, bays, closets, balconies."""

from __future__ import annotations

import numpy as np
from shapely import ops
from shapely.geometry import Point, Polygon, box

from .layout import (CorridorNetwork, Layout, Opening, Space, add_door, add_windows, connect, corridor_blocks,
                     exterior_pieces, shared_pieces)

ROOM_NAMES = {
    "bedroom": [["Bedroom"], ["Bedroom 2"], ["Bedroom 3"], ["Master", "Bedroom"], ["Bed 1"], ["Bed 2"]],
    "living": [["Living Room"], ["Lounge"], ["Living"], ["Reception", "Room"], ["Kitchen/Dining"], ["Dining"]],
    "kitchen": [["Kitchen"], ["Kit."]],
    "bathroom": [["Bath"], ["Bathroom"], ["WC"], ["En-suite"], ["Shower"]],
    "other": [["Study"], ["Utility"], ["Office"], ["Store"]],
}


def residential_layout(rng, *, wall: float | None = None) -> Layout:
    """A flat; ``wall`` (px) replaces the sampled wall thickness (the rng draws the same)."""
    width, height = int(rng.integers(900, 1250)), int(rng.integers(720, 950))
    margin = int(rng.integers(60, 90))
    bx0, by0, bx1, by1 = margin, margin, width - margin, height - margin - 20
    drawn = int(rng.integers(5, 15))
    wall = drawn if wall is None else wall
    net = _hall(rng, bx0, by0, bx1, by1)
    hall = net.polygon()
    outer = box(bx0, by0, bx1, by1)
    rooms = []
    for block in corridor_blocks(outer, hall):
        rooms += _partition(rng, block, depth=0)
    rooms = _merge_slivers(rooms)
    building = _chamfer(rng, outer) if rng.random() < 0.45 else outer
    rooms = [r.intersection(building) for r in rooms]
    rooms = [r for r in rooms if r.geom_type == "Polygon" and r.area > 4000]
    spaces = [Space("corridor", hall, "hall")] + [Space("room", r, "room") for r in rooms]
    layout = Layout(width, height, wall, spaces, net)
    if rng.random() < 0.5:
        _add_bay(rng, layout, outer)
    _name_rooms(rng, layout)
    _split_closet(rng, layout)
    if rng.random() < 0.6:
        _add_balcony(rng, layout, bx0, by0, bx1, by1, margin)
    _add_entrance(rng, layout)
    _add_doors(rng, layout)
    add_windows(rng, layout, per_side=1, width_range=(50, 120), skip=())
    return layout


def _hall(rng, bx0, by0, bx1, by1) -> CorridorNetwork:
    """A hall from the outer wall (the entrance) into the flat, sometimes with a turn."""
    w = int(rng.integers(30, 46)) * 2
    if rng.random() < 0.5:  # horizontal, entering from the left
        y = int(rng.integers(by0 + 200, by1 - 200))
        x_end = int(bx0 + (bx1 - bx0) * rng.uniform(0.45, 0.75))
        nodes, edges = [(bx0 + w // 2, y), (x_end, y)], [(0, 1, w)]
        if rng.random() < 0.4:
            y2 = y + int(rng.choice([-1, 1]) * rng.integers(130, 190))
            nodes.append((x_end, y2))
            edges.append((1, 2, w))
    else:  # vertical, entering from the bottom
        x = int(rng.integers(bx0 + 220, bx1 - 220))
        y_end = int(by1 - (by1 - by0) * rng.uniform(0.45, 0.7))
        nodes, edges = [(x, by1 - w // 2), (x, y_end)], [(0, 1, w)]
    return CorridorNetwork(nodes, edges)


def _partition(rng, rect: Polygon, depth: int) -> list[Polygon]:
    """Binary space partition into rooms 110..420 px a side; some cuts slanted."""
    x0, y0, x1, y1 = rect.bounds
    w, h = x1 - x0, y1 - y0
    if (max(w, h) < 420 and rng.random() < 0.7) or max(w, h) < 260 or depth > 4:
        return [rect]
    vertical = w > h if abs(w - h) > 60 else rng.random() < 0.5
    if (w if vertical else h) < 230:
        vertical = not vertical
    lo, hi = (x0, x1) if vertical else (y0, y1)
    if hi - lo < 230:
        return [rect]
    cut = int(rng.uniform(lo + 110, hi - 110))
    if rng.random() < 0.2 and min(w, h) < 330 and depth > 0:
        lean = int(rng.integers(-50, 51))  # a slanted wall; its two trapezoids are final rooms
        if vertical:
            a = Polygon([(x0, y0), (cut + lean, y0), (cut - lean, y1), (x0, y1)])
        else:
            a = Polygon([(x0, y0), (x1, y0), (x1, cut - lean), (x0, cut + lean)])
        return [a, rect.difference(a)]
    a, b = (box(x0, y0, cut, y1), box(cut, y0, x1, y1)) if vertical else (box(x0, y0, x1, cut), box(x0, cut, x1, y1))
    return _partition(rng, a, depth + 1) + _partition(rng, b, depth + 1)


def _merge_slivers(rooms: list) -> list:
    """Join each room narrower than 80 px to the neighbour it shares the longest wall with."""
    rooms = list(rooms)
    while True:
        slim = next((i for i, r in enumerate(rooms) if min(_size(r)) < 80), None)
        if slim is None:
            return rooms
        r = rooms.pop(slim)
        shared = [(r.intersection(s).length, j) for j, s in enumerate(rooms)]
        length, j = max(shared, default=(0, None))
        merged = ops.unary_union([r, rooms[j]]) if length > 0 else None
        if merged is not None and merged.geom_type == "Polygon":
            rooms[j] = merged.simplify(0)
        else:
            rooms.append(r)  # nothing to join: keep it, but stop trying
            return rooms


def _size(poly) -> tuple:
    x0, y0, x1, y1 = poly.bounds
    return x1 - x0, y1 - y0


def _chamfer(rng, outer: Polygon) -> Polygon:
    """Cut one corner of the building with a diagonal wall (a non-Manhattan outline)."""
    x0, y0, x1, y1 = outer.bounds
    a, b = int(rng.integers(90, 200)), int(rng.integers(90, 200))
    corner = rng.integers(4)
    tri = [Polygon([(x1 - a, y0), (x1, y0), (x1, y0 + b)]), Polygon([(x0, y0), (x0 + a, y0), (x0, y0 + b)]),
           Polygon([(x1, y1 - b), (x1, y1), (x1 - a, y1)]), Polygon([(x0, y1 - b), (x0 + a, y1), (x0, y1)])][corner]
    return outer.difference(tri)


def _add_bay(rng, layout: Layout, outer: Polygon) -> None:
    """A round bay: a half disc on an outer wall of a room, so that room has a curved wall."""
    outline = layout.outline()
    rooms = [k for k, s in enumerate(layout.spaces) if s.kind == "room"]
    for k in rng.permutation(rooms):
        space = layout.spaces[k]
        for p, q in exterior_pieces(space.polygon, outline):
            length = float(np.linalg.norm(q - p))
            if length < 160:
                continue
            radius = min(length / 2 - 20, float(rng.integers(60, 110)))
            centre = Point((p + q) / 2)
            if centre.x - radius < 12 or centre.y - radius < 12 or centre.x + radius > layout.width - 12 \
                    or centre.y + radius > layout.height - 12:
                continue
            disc = centre.buffer(radius, quad_segs=16).difference(outline)
            bay = ops.unary_union([space.polygon, disc])
            if bay.geom_type == "Polygon" and disc.area > 0:
                space.polygon = bay
                return


def _name_rooms(rng, layout: Layout) -> None:
    rooms = sorted((k for k, s in enumerate(layout.spaces) if s.kind == "room"),
                   key=lambda k: -layout.spaces[k].polygon.area)
    kinds = ["living", "bedroom", "kitchen", "bedroom", "bathroom", "bedroom", "other", "bathroom", "other"]
    used = set()
    for rank, k in enumerate(rooms):
        kind = kinds[rank] if rank < len(kinds) else "other"
        if layout.spaces[k].polygon.area < 18000 and kind not in ("bathroom",):
            kind = "bathroom" if rng.random() < 0.6 else "other"
        options = [n for n in ROOM_NAMES[kind] if " ".join(n) not in used] or ROOM_NAMES[kind]
        lines = list(options[rng.integers(len(options))])
        used.add(" ".join(lines))
        layout.spaces[k].type, layout.spaces[k].name_lines = kind, lines
    if rng.random() < 0.5:
        layout.spaces[0].name_lines = ["Hall"]


def _split_closet(rng, layout: Layout) -> None:
    """Carve a closet out of a bedroom's corner; it opens into that bedroom."""
    for k, space in enumerate(layout.spaces):
        x0, y0, x1, y1 = space.polygon.bounds
        if space.type != "bedroom" or abs(space.polygon.area - (x1 - x0) * (y1 - y0)) > 1:
            continue  # closets go in the corner of a rectangular bedroom
        if min(x1 - x0, y1 - y0) < 250 or rng.random() < 0.4:
            continue
        cw, ch = int(rng.integers(60, 90)), int(rng.integers(100, 150))
        closet = box(x1 - cw, y0, x1, y0 + ch) if rng.random() < 0.5 else box(x0, y1 - ch, x0 + cw, y1)
        space.polygon = space.polygon.difference(closet)
        layout.spaces.append(Space("room", closet, "closet", ["Closet"] if rng.random() < 0.4 else ["CL"]))
        return


def _add_balcony(rng, layout: Layout, bx0, by0, bx1, by1, margin) -> None:
    """A balcony outside the building along a room's outer wall, behind a railing."""
    outline = layout.outline()
    depth = int(rng.integers(30, max(31, margin - 26)))
    for k in rng.permutation(len(layout.spaces)):
        space = layout.spaces[k]
        if space.kind != "room" or space.type == "closet":
            continue
        for p, q in exterior_pieces(space.polygon, outline):
            if abs(p[0] - q[0]) > 1 and abs(p[1] - q[1]) > 1:
                continue  # only on a straight, axis-aligned wall
            length = float(np.linalg.norm(q - p))
            if length < 150:
                continue
            a, b = np.minimum(p, q), np.maximum(p, q)
            if a[1] == b[1] == by0:
                bal = box(a[0] + 10, by0 - depth, b[0] - 10, by0)
            elif a[1] == b[1] == by1:
                bal = box(a[0] + 10, by1, b[0] - 10, by1 + depth)
            elif a[0] == b[0] == bx1:
                bal = box(bx1, a[1] + 10, bx1 + depth, b[1] - 10)
            elif a[0] == b[0] == bx0:
                bal = box(bx0 - depth, a[1] + 10, bx0, b[1] - 10)
            else:
                continue
            if bal.intersects(outline.buffer(-1)):
                continue
            layout.spaces.append(Space("room", bal, "balcony", ["Balcony"] if rng.random() < 0.7 else []))
            layout.railings.append(len(layout.spaces) - 1)
            return


def _add_entrance(rng, layout: Layout) -> None:
    net, outline = layout.corridors, layout.outline()
    end = np.array(net.nodes[0], float)
    for p, q in exterior_pieces(layout.spaces[0].polygon, outline):
        mid = (p + q) / 2
        if np.linalg.norm(mid - end) <= net.node_width(0):
            length = float(np.linalg.norm(q - p))
            width = min(float(rng.integers(36, 50)), length - layout.wall - 2)
            layout.openings.append(Opening("entrance", mid, (q - p) / length, width, (0,), "swing", 0))
            return


def _add_doors(rng, layout: Layout) -> None:
    wall = layout.wall
    min_piece = 50 + 2 * wall

    def door_width(i, j):
        return float(rng.integers(28, 40))

    def symbol(i, j):
        if {layout.spaces[i].type, layout.spaces[j].type} & {"balcony", "closet"}:
            return "sliding" if rng.random() < 0.7 else "swing"
        return ["swing", "swing", "swing", "bare", "double"][rng.integers(5)]

    hall = layout.spaces[0].polygon
    for k, space in enumerate(layout.spaces[1:], start=1):
        if space.type in ("closet", "balcony"):
            continue
        pieces = [p for p in shared_pieces(space.polygon, hall) if np.linalg.norm(p[1] - p[0]) > min_piece]
        if pieces:
            add_door(rng, layout, k, 0, pieces[0], door_width(k, 0), symbol(k, 0))
    for k, space in enumerate(layout.spaces):  # closets and balconies open from their own room
        if space.type not in ("closet", "balcony"):
            continue
        for j, other in enumerate(layout.spaces):
            if j != k and other.kind == "room" and other.type not in ("closet", "balcony"):
                pieces = [p for p in shared_pieces(space.polygon, other.polygon)
                          if np.linalg.norm(p[1] - p[0]) > min_piece]
                if pieces and add_door(rng, layout, k, j, pieces[0], door_width(k, j), symbol(k, j)):
                    break
    connect(rng, layout, [0], door_width=door_width, symbol_for=symbol, min_piece=min_piece)
