"""Public-building layouts: corridor networks (I, L, T, +, loop) lined with rooms on both sides."""

from __future__ import annotations

import numpy as np
from shapely.geometry import box

from .layout import (CorridorNetwork, Layout, Opening, Space, add_door, add_windows, connect, corridor_blocks,
                     exterior_pieces, shared_pieces, split_strips)

SHAPES = ("I", "L", "T", "+", "loop")
BIG_NAMES = [["Radiology"], ["Pharmacy"], ["Treatment"], ["X-Ray"], ["Ultrasound"], ["Physio"], ["Admin"],
             ["Seminar", "Room"], ["Staff", "Room"], ["Day", "Room"], ["Nurse", "Station"], ["Laboratory"],
             ["Outpatients"], ["Records"], ["Waiting", "Area"], ["Plant", "Room"], ["Library"], ["Canteen"]]
NUMBERED = ["Ward", "Office", "Consulting", "Theatre", "Bay", "Clinic", "Exam"]
DOOR_SYMBOLS = ("swing", "swing", "swing", "swing", "double", "sliding", "bare")
SMALL_NAMES = [["WC"], ["Store"], ["Cleaner"], ["Linen"], ["Sluice"], ["Shower"], ["Utility"]]


#: px between a corridor's wall faces at the least, where the wall is given (the varied style): as
#: wide as a door (30-46 px here). Its thick walls drawn at a small scale left 14-30 px of a 36-70 px
#: corridor on a fifth of its hospital plans, narrower than the doors into it
MIN_CLEAR = 40


def hospital_layout(rng, *, wall: float | None = None) -> Layout:
    """A hospital floor; ``wall`` (px) replaces the sampled wall thickness (the rng draws the same)."""
    width, height = int(rng.integers(1100, 1320)), int(rng.integers(820, 960))
    margin = int(rng.integers(55, 80))
    bx0, by0, bx1, by1 = margin, margin, width - margin, height - margin - 20
    drawn = int(rng.choice([3, 4, 5])) if rng.random() < 0.3 else int(rng.integers(6, 13))
    given = wall is not None
    wall = drawn if wall is None else wall
    shape = SHAPES[rng.integers(len(SHAPES))]
    # the preset keeps its plans byte for byte (the bundled example, the tests' hand-checked plans)
    net = _corridor_network(rng, shape, bx0, by0, bx1, by1, min_width=wall + MIN_CLEAR if given else 0.0)
    corridor = net.polygon()
    outer = box(bx0, by0, bx1, by1)
    spaces = [Space("corridor", corridor, "corridor")]
    for block in corridor_blocks(outer, corridor):
        spaces += _block_rooms(rng, block, corridor)
    layout = Layout(width, height, wall, spaces, net)
    _name_rooms(rng, layout)
    _add_entrance(rng, layout)
    _add_doors(rng, layout)
    add_windows(rng, layout, per_side=2, width_range=(40, 90))
    return layout


def _corridor_network(rng, shape, bx0, by0, bx1, by1, *, min_width: float = 0.0) -> CorridorNetwork:
    """Corridors ``min_width`` px wide at least, wall to wall centre (the draw is made all the same,
    so the rest of a plan's layout does not change with it)."""
    def w():
        return max(int(rng.integers(18, 36)) * 2, 2 * int(np.ceil(min_width / 2)))

    depth = int(rng.integers(150, 260))
    yc = int(rng.integers(by0 + depth, by1 - depth))
    xv = int(rng.integers(bx0 + 300, bx1 - 300))
    wh, wv = w(), w()
    left, right = bx0 + wh // 2, bx1 - wh // 2
    if rng.random() < 0.35:  # the far end stops short of the outer wall: a dead end inside
        right = bx1 - int(rng.integers(150, 240))
    if shape == "I":
        nodes, edges = [(left, yc), (right, yc)], [(0, 1, wh)]
    elif shape == "L":
        down = rng.random() < 0.5
        yend = by1 - wv // 2 if down else by0 + wv // 2
        nodes, edges = [(left, yc), (xv, yc), (xv, yend)], [(0, 1, wh), (1, 2, wv)]
    elif shape == "T":
        to_wall = by1 - wv // 2
        yend = to_wall if rng.random() < 0.6 else by1 - int(rng.integers(140, 220))
        if yend - yc < 120:  # a stem stopping short of the main corridor is no stem: run it to the wall
            yend = to_wall
        nodes = [(left, yc), (xv, yc), (right, yc), (xv, yend)]
        edges = [(0, 1, wh), (1, 2, wh), (1, 3, wv)]
    elif shape == "+":
        nodes = [(left, yc), (xv, yc), (right, yc), (xv, by1 - wv // 2), (xv, by0 + wv // 2)]
        edges = [(0, 1, wh), (1, 2, wh), (1, 3, wv), (1, 4, wv)]
    else:  # loop, with a stub from the entrance
        y0 = int(rng.integers(by0 + 150, by0 + 230))
        y1 = int(rng.integers(by1 - 230, by1 - 150))
        x0 = int(rng.integers(bx0 + 180, bx0 + 280))
        x1 = int(rng.integers(bx1 - 280, bx1 - 180))
        ym = (y0 + y1) // 2
        ws = w()
        nodes = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, ym), (bx0 + ws // 2, ym)]
        edges = [(0, 1, wh), (1, 2, wv), (2, 3, wh), (3, 4, wv), (4, 0, wv), (4, 5, ws)]
        return CorridorNetwork(nodes, edges)
    if shape in ("I", "T") and rng.random() < 0.6:  # another branch, up or down, off the main corridor
        xb = int(rng.integers(bx0 + 250, bx1 - 250))
        if abs(xb - xv) > 260 and left + 200 < xb < right - 120:
            up = shape == "T" or rng.random() < 0.5
            wb = w()
            yend = to_wall = by0 + wb // 2 if up else by1 - wb // 2
            if rng.random() < 0.4:
                yend = yc - int(rng.integers(160, 240)) if up else yc + int(rng.integers(160, 240))
                # a dead end closer to the outer wall than a room is deep would leave a sliver of
                # rooms a few pixels high between them: run on to the wall instead
                if (yend - to_wall if up else to_wall - yend) < 95:
                    yend = to_wall
            a, b = _split_edge(nodes, edges, xb, yc)
            nodes.append((xb, yend))
            edges.append((a, len(nodes) - 1, wb))
    return CorridorNetwork(nodes, edges)


def _split_edge(nodes, edges, x, y):
    """Split the horizontal edge under (x, y) at x; return (new node, 0)."""
    for k, (a, b, w) in enumerate(edges):
        (xa, ya), (xb, yb) = nodes[a], nodes[b]
        if ya == yb == y and min(xa, xb) < x < max(xa, xb):
            nodes.append((x, y))
            m = len(nodes) - 1
            edges[k] = (a, m, w)
            edges.append((m, b, w))
            return m, 0
    raise ValueError("no corridor edge under the branch point")


def _block_rooms(rng, block, corridor) -> list[Space]:
    """Front rooms in strips along the block's corridor side; back rooms behind deep strips."""
    x0, y0, x1, y1 = block.bounds
    sides = {"top": box(x0, y0 - 1, x1, y0 + 1), "bottom": box(x0, y1 - 1, x1, y1 + 1),
             "left": box(x0 - 1, y0, x0 + 1, y1), "right": box(x1 - 1, y0, x1 + 1, y1)}
    touch = {k: corridor.intersection(s).length for k, s in sides.items()}
    side = max(touch, key=touch.get)
    if touch[side] < 40:
        side = "top" if x1 - x0 >= y1 - y0 else "left"
    horizontal = side in ("top", "bottom")
    lo, hi = (x0, x1) if horizontal else (y0, y1)
    dlo, dhi = (y0, y1) if horizontal else (x0, x1)
    cuts = split_strips(rng, lo, hi, (95, 230))
    depth = dhi - dlo
    front = int(rng.integers(140, min(230, depth - 140) + 1)) if depth > 330 else None
    back_cuts = cuts if rng.random() < 0.6 else cuts[::2] + ([cuts[-1]] if len(cuts) % 2 == 0 else [])
    if front is None:
        rooms = [_rect(horizontal, a, b, dlo, dhi) for a, b in zip(cuts, cuts[1:])]
    else:  # front rooms on the corridor side, back rooms (sometimes two strips wide) behind them
        near_lo = side in ("top", "left")
        split = dlo + front if near_lo else dhi - front
        front_span, back_span = ((dlo, split), (split, dhi)) if near_lo else ((split, dhi), (dlo, split))
        rooms = [_rect(horizontal, a, b, *front_span) for a, b in zip(cuts, cuts[1:])]
        rooms += [_rect(horizontal, a, b, *back_span) for a, b in zip(back_cuts, back_cuts[1:])]
    return [Space("room", r, "room") for r in rooms]


def _rect(horizontal, a, b, c, d):
    return box(a, c, b, d) if horizontal else box(c, a, d, b)


def _name_rooms(rng, layout: Layout) -> None:
    floor = int(rng.integers(1, 6))
    wing = int(rng.integers(1, 10))
    numbers = rng.random() < 0.6
    counters = {}
    rooms = [s for s in layout.spaces if s.kind == "room"]
    specials = list(rng.permutation(len(rooms))[:3])
    for k, space in enumerate(rooms):
        area = space.polygon.area
        if k == specials[0]:
            space.type, space.name_lines = "stairs", ["Stairs"]
        elif k == specials[1]:
            space.type, space.name_lines = "lift", ["Lift"]
        elif k == specials[2] and area > 25000:
            space.type, space.name_lines = "lobby", [["Lobby"], ["Reception"], ["Waiting"]][rng.integers(3)]
        elif area < 20000 and rng.random() < 0.7:
            space.type, space.name_lines = "service", list(SMALL_NAMES[rng.integers(len(SMALL_NAMES))])
        elif rng.random() < 0.45:
            word = NUMBERED[rng.integers(len(NUMBERED))]
            counters[word] = counters.get(word, 0) + 1
            space.type, space.name_lines = word.lower(), [f"{word} {counters[word]}"]
        else:
            space.type, space.name_lines = "clinical", list(BIG_NAMES[rng.integers(len(BIG_NAMES))])
        if rng.random() < 0.06 and space.type in ("service", "clinical"):
            space.name_lines = []  # an unlabelled store room
        if numbers and space.name_lines:
            space.number = f"{floor}{wing}{k:02d}" + ("A" if rng.random() < 0.15 else "")
    corridor = layout.spaces[0]
    if rng.random() < 0.3:
        corridor.name_lines = [f"Corridor {floor}{wing}00"]


def _add_entrance(rng, layout: Layout) -> None:
    """An entrance at a corridor end that meets the outer wall."""
    net, outline = layout.corridors, layout.outline()
    corridor = layout.spaces[0].polygon
    for piece in exterior_pieces(corridor, outline):
        length = float(np.linalg.norm(piece[1] - piece[0]))
        mid = (piece[0] + piece[1]) / 2
        ends = [i for i in range(len(net.nodes)) if net.degree(i) == 1]
        if length < 100 and any(np.linalg.norm(mid - np.array(net.nodes[i])) <= net.node_width(i) for i in ends):
            width = length - layout.wall - 2
            u = (piece[1] - piece[0]) / length
            symbol = ["double", "bare", "sliding"][rng.integers(3)]
            layout.openings.append(Opening("entrance", mid, u, width, (0,), symbol))
            return


def _add_doors(rng, layout: Layout) -> None:
    wall = layout.wall
    corridor = layout.spaces[0].polygon

    def door_width(i, j):
        big = {"lobby", "ward", "theatre", "clinical"}
        types = {layout.spaces[i].type, layout.spaces[j].type}
        if types & big and rng.random() < 0.4:
            return float(rng.integers(56, 76))
        return float(rng.integers(30, 46))

    def symbol(i, j):
        return DOOR_SYMBOLS[rng.integers(len(DOOR_SYMBOLS))]

    for k, space in enumerate(layout.spaces[1:], start=1):
        pieces = [p for p in shared_pieces(space.polygon, corridor) if np.linalg.norm(p[1] - p[0]) > 60 + 2 * wall]
        if pieces:
            width = door_width(0, k)
            sym = "double" if width > 55 else symbol(0, k)
            add_door(rng, layout, k, 0, pieces[0], width, sym, where="end" if rng.random() < 0.5 else "any")
    n = len(layout.spaces)
    for i in range(1, n):  # a few doors between neighbouring rooms
        for j in range(i + 1, n):
            if rng.random() < 0.08 and layout.spaces[i].polygon.buffer(1).intersects(layout.spaces[j].polygon):
                pieces = [p for p in shared_pieces(layout.spaces[i].polygon, layout.spaces[j].polygon)
                          if np.linalg.norm(p[1] - p[0]) > 60 + 2 * wall]
                if pieces:
                    add_door(rng, layout, i, j, pieces[0], float(rng.integers(30, 44)), symbol(i, j))
    connect(rng, layout, [0], door_width=door_width, symbol_for=symbol, min_piece=60 + 2 * wall)
