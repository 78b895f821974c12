"""Composing the graph stages into a floortopo.map/1 map, with indoor, branch and trunk edges."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InvalidImageError
from ..mapschema import FloorMap
from .corridors import is_corridor, merge_corridor_pieces, region_shape
from .doors import DoorRegion, add_door_node, find_doors
from .masks import denoise
from .rooms import (doorless_small_rooms, enclosed_fixtures, exterior_mask, heavy_strokes, islands, label_rooms,
                    lone_frames, sheet_footprint, split_at_names, split_at_necks, thinly_closed)
from .semantic import name_of, room_texts, separate_names
from .skeleton import corridor_graph, corridor_width


@dataclass(frozen=True)
class GraphOptions:
    """Options of the graph stages (the ``[graph]`` table of a pipeline config)."""

    # wall-crack closing kernel, fraction of wall thickness: a whole thickness seals the breaks a
    # network leaves in thin partitions (0.5 before; fitted on R3D train, CVC-FP's training families
    # and the varied style's seed 5000: unet's R3D train rooms 58.4 -> 60.5 %, CVC 46.6 -> 49.7 %)
    close_fraction: float = 1.0
    min_door_fraction: float = 1.0  # door specks below (fraction * thickness)^2 px are dropped
    min_room_area: float = 100.0  # px; rooms below max(this, (room_fraction * thickness)^2) are specks
    room_fraction: float = 3.0
    # ...and below this fraction of the building's footprint: a room is at least 1 m^2 of a 10 000 m^2
    # floor. Sliver pockets in a scan's wall and window symbols outnumber its rooms, which defeats the
    # median rule below (CVC-FP training families, unet maps: room FP 43.5 -> 36.6 %, recall unchanged)
    footprint_fraction: float = 1e-4
    relative_min_area: float = 0.05  # ...and below this fraction of the median room area
    # ...unless a door leads in and the space is at least closet_door_area * (door width)^2, down to
    # closet_fraction of those floors: closets and WCs behind their doors (R3D train, truth masks:
    # rooms 82.2 -> 85.9 %; unet maps 69.6 -> 72.3 %, FP 7.0 % either way; CVC-FP's training
    # families 60.7 -> 60.2 %, one room; synthetic 93.3 -> 93.5 %)
    closet_fraction: float = 0.25
    closet_door_area: float = 0.6
    # a space is split where it narrows to neck_fraction * the median door's width between parts
    # neck_ratio times as wide as that and each at least neck_part of the median space (see
    # split_at_necks); where no door joins the parts, an opening of type "passage" does. R3D train's
    # validation tenth, unet maps: rooms 65.6 -> 73.2 %, doors 59.2 -> 69.4 %, rooms by IoU R/P
    # 63.1/88.4 -> 72.6/89.1 (74.5 % rooms with neck_part 0); CVC-FP's training families rooms by IoU
    # R/P 52.4/53.8 -> 58.6/47.7; synthetic seed 5000 96.2 -> 96.5 %. neck_part 0.15, not 0: a
    # furnished occupancy map (SIMP Map.png) splits between its desks below it (10 of 12 rooms,
    # precision 0.83; 0.67 at 0.1). 0 turns splitting off; so does a plan with no doors, which
    # gives no doorway's width
    neck_fraction: float = 1.0
    neck_ratio: float = 1.6
    neck_part: float = 0.15
    footprint_gap: float = 6.0  # outer-wall gaps up to this many wall thicknesses still enclose rooms (more
    # where the building would not close otherwise: see enclosing_footprint)
    # a space the footprint encloses only by closing gaps, and which runs along walls heavier than
    # margin_stroke * the heavy walls' width for under margin_share of its outline, is a margin fenced
    # by dimension lines (see thinly_closed). Tuning sets, against no rule: R3D train unet maps room
    # FP 8.1 -> 7.5 %, recall unchanged; CVC-FP's training families room FP 51.3 -> 46.6 %, door FP
    # 142 -> 126 %, rooms by IoU R/P 58.1/48.5 -> 57.6/49.8; synthetic unet maps unchanged,
    # classical's one room of 93 fewer (a doorless hairline room open through its window)
    margin_stroke: float = 0.3
    margin_share: float = 0.5
    # a space in a hole of one other space and under island_share of its area, whose doors lead only
    # into it, is furniture drawn closed (see islands). CVC-FP's training families, unet maps: room
    # FP 46.6 -> 45.0 %, door FP 126 -> 119 % (a car's pieces and doors in its garage), one room of
    # 190 fewer; R3D train and synthetic unchanged (0.35 and 0.5 the same)
    island_share: float = 0.2
    # the only space of a part of the sheet under frame_share of the largest part, with no door or
    # opening, is a title cartouche or legend drawn closed (see lone_frames; 0: off). Tuning sets,
    # auto's maps: CVC-FP's 61 training-family plans false rooms 99 -> 98 (plan 10's title oval),
    # R3D train's 58 and the synthetic tuning plans unchanged
    frame_share: float = 0.1
    # a "door" narrower than this share of the plan's median door is a crack the network left in a
    # wall, not a way through, unless no other door joins its rooms (see _without_cracks). Tuning sets
    # (auto maps, door FP, recall unchanged on each): R3D train's last 18 21.5 -> 19.0 %, 10 CVC-FP
    # training-family plans 117 -> 100 % (96 % dropping every crack), synthetic 1.7 % either way;
    # 0.4 and 0.5 (unet maps) cost a true door on R3D and on CVC-FP
    min_door_share: float = 0.3
    # a door whose centre lies within twin_reach of the plan's median door width of a wider door
    # joining the same two spaces is a piece of that door (a leaf line or a blip split it), not a
    # second door (see _without_twins; 0: off). Tuning sets, auto maps, door FP (recall unchanged on
    # each): 58 R3D train plans 14.7 -> 13.3 %, 12 CVC-FP training-family plans 83.8 -> 80.8 %,
    # synthetic 4.6 -> 4.4 %; 0.6: R3D 13.9 %; 1.3: R3D 12.4 % but doors found 84.8 -> 84.2 %
    twin_reach: float = 0.9
    # a door region with one room on every side that lies against a wall, and reaches another room
    # through at most through_wall wall thicknesses of it, joins the two: the network marks a door
    # drawn as a swing on an unbroken wall line on its swing side (see find_doors; 0: off), if it is
    # at least through_share of the median in-wall door wide and no other doors join its rooms (see
    # _across_kept). Tuning plans, auto maps: varied seed 5000's first 30 doors 83.7 -> 85.7 % (those
    # drawn on the wall line 58.7 -> 68.3 %), door FP the same, one room more; R3D train's 58, the
    # synthetic 36 and CVC-FP's first 12 the same to the last door. Without the two conditions: R3D
    # door FP 13.3 -> 16.0 % (washbasins against walls), synthetic 4.7 -> 5.3 %
    through_wall: float = 1.5
    through_share: float = 0.6
    # a space that holds names printed name_gap text heights apart or more is split into a part per
    # name, each at least name_part of the median space (see split_at_names; 0: off): where it prints
    # room areas, a name per area; where it prints none, only a hall of name_hall median spaces or more
    # (R3D's truth keeps an open-plan "Kitchen" and "Reception Room" one room: those spaces are at most
    # 18 median spaces on R3D train; Cleveland's concourses and lobby 140-240). Tuning sets, auto maps:
    # CVC-FP's training families (first 33 plans) rooms by IoU R/P 73.5/79.7 -> 85.0/81.5, R3D train
    # room FP 200 -> 208 of 1833 (kitchens and dining areas printed with their own area in open-plan
    # rooms R3D labels as one), rooms and doors the same, synthetic tuning plans unchanged; Cleveland's
    # printed names 19 -> 24 of 44 (gap 2, not 3: its hand lettering is large)
    name_part: float = 0.25
    name_gap: float = 2.0
    name_hall: float = 25.0
    min_elongation: float = 4.0  # corridor shape rule
    min_doors: int = 3
    corner_angle: float = 40.0  # degrees of turn that make a corridor corner
    text_centres: bool = True  # a room's name position replaces its computed centre


@dataclass
class Topology:
    map: FloorMap
    rooms: np.ndarray  # (H, W) int32 region labels
    timings: dict = field(default_factory=dict)


@dataclass
class Spaces:
    """What a map takes from its class map alone, before any text: the spaces, the doors between them
    and the spaces that are furniture drawn closed (:func:`read_spaces`). :func:`build_map` works on a
    copy, so one plan's spaces serve each build of its map (again after the re-read of small names)."""

    labels: np.ndarray  # (H, W) int32 space labels
    regions: list
    doors: list
    fixtures: set  # furniture drawn closed (see enclosed_fixtures)
    islands: set  # spaces in a hole of one other whose doors lead only into it: furniture unless named
    timings: dict = field(default_factory=dict)


class _Laps:
    """Seconds per stage, each lap from the end of the last."""

    def __init__(self):
        self.timings, self._clock = {}, time.perf_counter()

    def __call__(self, name: str) -> None:
        now = time.perf_counter()
        self.timings[name] = now - self._clock
        self._clock = now


def read_spaces(classes: np.ndarray, options: GraphOptions = GraphOptions()) -> Spaces:
    """The spaces of a class map and the doors between them (denoising, room labelling, doors)."""
    lap = _Laps()
    masks = denoise(classes, close_fraction=options.close_fraction, min_door_fraction=options.min_door_fraction)
    lap("denoise")
    footprint = sheet_footprint(~masks.free, max(1, int(round(options.footprint_gap * masks.thickness))))
    min_area = max(options.min_room_area, (options.room_fraction * masks.thickness) ** 2,
                   options.footprint_fraction * float(np.count_nonzero(footprint)))
    labels, regions = label_rooms(masks.free, min_area=min_area, relative_min_area=options.relative_min_area,
                                  footprint=footprint, provisional=options.closet_fraction)
    if options.margin_stroke > 0:
        footprint, regions = _drop_margins(masks, labels, regions, footprint, options)
    cuts = []
    door_sides = masks.door_parts.stats[1:, 2:4]
    if options.neck_fraction > 0 and len(door_sides):
        neck = options.neck_fraction * float(np.median(door_sides.max(axis=1)))
        part = max(min_area, options.neck_part * float(np.median([r.area for r in regions]))) if regions else min_area
        regions, cuts = split_at_necks(labels, regions, neck=neck, ratio=options.neck_ratio, min_area=part,
                                       thickness=masks.thickness)
    outside = masks.free & ~footprint
    lap("rooms")
    reach = int(np.ceil(options.through_wall * masks.thickness))
    doors = find_doors(masks.door_parts, masks.window_parts, labels, outside, wall=masks.wall, reach=reach)
    # a door found only through a wall (see _across_kept) makes no speck a closet: a blot beside a
    # wall would give every pocket behind it a way in
    specks = doorless_small_rooms(regions, [d for d in doors if not d.across], door_area=options.closet_door_area)
    if specks:  # the doors again, as they are without the specks
        labels[np.isin(labels, list(specks))] = 0
        regions = [r for r in regions if r.label not in specks]
        doors = find_doors(masks.door_parts, masks.window_parts, labels, outside, wall=masks.wall, reach=reach)
    doors = _without_twins(_without_cracks(_across_kept(doors, options.through_share),
                                           options.min_door_share), options.twin_reach)
    doors += _passages(cuts, doors)
    for d in doors:
        if d.kind == "stray":  # free space again, so a corridor's skeleton runs on through it
            y0, x0, crop = d.pixels
            labels[y0:y0 + crop.shape[0], x0:x0 + crop.shape[1]][crop] = d.rooms[0]
    doors = [d for d in doors if d.kind != "stray"]
    fixtures = enclosed_fixtures(labels, regions, doors, outside, reach=masks.thickness + 2)
    if options.frame_share > 0:
        fixtures |= lone_frames(regions, doors, footprint, max_share=options.frame_share)
    found = islands(labels, regions, doors, max_share=options.island_share,
                    max_elongation=options.min_elongation) if options.island_share > 0 else set()
    lap("doors")
    return Spaces(labels, regions, doors, fixtures, found, lap.timings)


def build_map(classes: np.ndarray, texts=(), options: GraphOptions = GraphOptions(), *,
              spaces: Spaces | None = None) -> Topology:
    """The topological semantic map of a class map (and the OCR texts of the same plan); ``spaces``:
    its :func:`read_spaces` with the same options, where they are read already (left as they are)."""
    if spaces is None:  # read here: no one else holds them, so no copy
        spaces = read_spaces(classes, options)
        labels, doors = spaces.labels, spaces.doors
    elif not isinstance(spaces, Spaces) or spaces.labels.shape != np.shape(classes):
        raise InvalidImageError(f"build_map's spaces must be read_spaces of its (H, W) class map of shape "
                                f"{np.shape(classes)}; got {type(spaces).__name__} "
                                f"{getattr(getattr(spaces, 'labels', None), 'shape', '')}")
    else:
        labels = spaces.labels.copy()
        doors = [replace(d) for d in spaces.doors]  # a corridor's merge renames the rooms a door joins
    lap = _Laps()
    regions = list(spaces.regions)
    fixtures = set(spaces.fixtures)
    if spaces.islands:  # ...but a space with a name of its own is a room (a kitchen in a hall)
        fixtures |= spaces.islands - {label for label, boxes in room_texts(texts, labels).items() if name_of(boxes)[0]}
    if fixtures:  # ...and the "doors" of an island are gaps in its outline
        labels[np.isin(labels, list(fixtures))] = 0
        regions = [r for r in regions if r.label not in fixtures]
        doors = [d for d in doors if not fixtures & set(d.rooms)]
    if options.name_part > 0 and texts:
        regions, doors = _split_by_names(labels, regions, doors, texts, options)
    by_room = room_texts(texts, labels)
    named = {r.label: name_of(by_room.get(r.label, [])) for r in regions}
    lap("names")
    door_count = {}  # ways in and out: doors and entrances, not windows
    for d in doors:
        if d.type == "window":
            continue
        for r in d.rooms:
            door_count[r] = door_count.get(r, 0) + 1
    corridor_labels = set()
    median = _median_door_width(doors)
    min_width = 0.4 * median if median is not None else 0.0  # people fit through doors
    shapes = {}
    for r in regions:
        x, y, w, h = r.bbox
        shapes[r.label] = region_shape(labels[y:y + h, x:x + w] == r.label)
        if is_corridor(named[r.label][0], shapes[r.label], door_count.get(r.label, 0),
                       min_elongation=options.min_elongation, min_doors=options.min_doors, min_width=min_width):
            corridor_labels.add(r.label)
    merge_corridor_pieces(labels, regions, doors, named, corridor_labels, shapes=shapes)
    lap("corridors")
    fmap = FloorMap(int(classes.shape[1]), int(classes.shape[0]))
    ids = _space_nodes(fmap, regions, named, corridor_labels, options)
    graphs = {}
    for label in sorted(corridor_labels):
        r = next(r for r in regions if r.label == label)
        x, y, w, h = r.bbox
        mask = labels[y:y + h, x:x + w] == label
        width = shapes[label].median_width if label in shapes else corridor_width(mask)  # measured above
        g = corridor_graph(mask, width=width, corner_angle=options.corner_angle)
        g.nodes = [(px + x, py + y) for px, py in g.nodes]
        g.edges = [(a, b, length, (np.asarray(poly, float) + [x, y]).tolist()) for a, b, length, poly in g.edges]
        graphs[label] = g
    lap("intersections")
    inter_ids = _intersection_nodes(fmap, graphs)
    _door_nodes(fmap, doors, ids, corridor_labels, graphs, inter_ids)
    lap("edges")
    return Topology(fmap, labels, {**spaces.timings, **lap.timings})


def _drop_margins(masks, labels, regions, footprint, options):
    """The footprint and regions less the margins that thin strokes fence (see
    :func:`~floortopo.graph.rooms.thinly_closed`); ``labels`` is cleared there in place."""
    heavy = heavy_strokes(masks.wall, options.margin_stroke) | masks.door | masks.window
    light = (masks.wall & ~heavy) | (masks.free & ~footprint)
    margins = thinly_closed(labels, regions, heavy, light, exterior_mask(masks.free), min_share=options.margin_share)
    if not margins:
        return footprint, regions
    footprint = footprint & ~np.isin(labels, list(margins))
    labels[~footprint] = 0
    return footprint, [r for r in regions if r.label not in margins]


def _split_by_names(labels, regions, doors, texts, options):
    """``regions`` and ``doors`` with each space that holds names printed apart split into a part
    per name (see :func:`~floortopo.graph.rooms.split_at_names`; ``labels`` in place): each door
    then joins the part it touches, and parts no door joins meet at an opening of type "passage".
    A space that prints room areas is split by them (see :func:`separate_names`); one that prints
    none only where it is a hall of name_hall median spaces or more."""
    median = float(np.median([r.area for r in regions])) if regions else 0.0
    area = {r.label: r.area for r in regions}
    seeds = {}
    for label, boxes in room_texts(texts, labels).items():
        found, sized = separate_names(boxes, gap=options.name_gap)
        if len(found) >= 2 and (sized or area.get(label, 0) >= options.name_hall * median):
            seeds[label] = found
    if not seeds:
        return regions, doors
    regions, cuts, parts = split_at_names(labels, regions, seeds, min_area=options.name_part * median)
    if not parts:
        return regions, doors
    doors = [replace(d, rooms=tuple(_part_at(labels, d, r, parts[r]) if r in parts else r for r in d.rooms))
             for d in doors]
    return regions, doors + _passages(cuts, doors)


def _part_at(labels, door, label: int, parts: list) -> int:
    """The part of the split space ``label`` that ``door`` touches most (its pixels grown by a few),
    else the part nearest its centre."""
    import cv2

    h, w = labels.shape
    if door.pixels:
        y0, x0, crop = door.pixels
        pad = 3
        ya, xa = max(0, y0 - pad), max(0, x0 - pad)
        yb, xb = min(h, y0 + crop.shape[0] + pad), min(w, x0 + crop.shape[1] + pad)
        grown = np.zeros((yb - ya, xb - xa), np.uint8)
        grown[y0 - ya:y0 - ya + crop.shape[0], x0 - xa:x0 - xa + crop.shape[1]] = crop
        grown = cv2.dilate(grown, np.ones((2 * pad + 1, 2 * pad + 1), np.uint8)) > 0
        near = labels[ya:yb, xa:xb][grown]
        counts = [int(np.count_nonzero(near == p)) for p in parts]
        if max(counts) > 0:
            return parts[int(np.argmax(counts))]
    cx, cy = (int(round(v)) for v in door.centre)
    reach = max(8, int(door.width))
    while True:  # a window round the centre, widened until it takes in a part
        ya, xa = max(0, cy - reach), max(0, cx - reach)
        ys, xs = np.nonzero(np.isin(labels[ya:cy + reach + 1, xa:cx + reach + 1], parts))
        if len(ys) or reach > max(h, w):
            break
        reach *= 2
    if not len(ys):
        return parts[0]
    k = int(np.argmin((xs + xa - door.centre[0]) ** 2 + (ys + ya - door.centre[1]) ** 2))
    return int(labels[ys[k] + ya, xs[k] + xa])


def _median_door_width(doors) -> float | None:
    """The median width of ``doors``' doors (not openings or strays); None where there is none."""
    widths = [d.width for d in doors if d.kind == "door"]
    return float(np.median(widths)) if widths else None


def _across_kept(doors, share: float) -> list:
    """``doors`` with each door found through a wall a stray again unless it is at least ``share``
    of the median in-wall door's width and gives a way between two rooms that no chain of the other
    doors joins: beside a wall a network also blots fixtures (a washbasin, a lift's cross), but a
    door drawn on the wall line is the way into a room that has no other (widest first)."""
    import networkx as nx

    walled = [d for d in doors if d.kind == "door" and not d.across]
    median = _median_door_width(walled)
    least = share * median if median is not None else 0.0
    ways = nx.Graph([d.rooms for d in walled])
    kept = set()
    for i in sorted((i for i, d in enumerate(doors) if d.across), key=lambda i: -doors[i].width):
        a, b = doors[i].rooms
        if doors[i].width >= least and not _linked(ways, a, b):
            kept.add(i)
            ways.add_edge(a, b)
    return [DoorRegion(d.centre, d.width, d.rooms[:1], "stray", None, d.pixels) if d.across and i not in kept
            else d for i, d in enumerate(doors)]


def _without_cracks(doors, share: float) -> list:
    """``doors`` less the doors narrower than ``share`` of their median width (no one walks through)
    whose two rooms a chain of the other doors joins anyway: a narrow door that is the only way
    between two parts of the plan is a door the network found only part of, and dropping it would
    cut them apart."""
    import networkx as nx

    median = _median_door_width(doors)
    if share <= 0 or median is None:
        return doors
    least = share * median
    cracks = {i for i, d in enumerate(doors) if d.kind == "door" and d.width < least}
    ways = nx.Graph([d.rooms for i, d in enumerate(doors) if i not in cracks and d.kind == "door"])
    return [d for i, d in enumerate(doors) if i not in cracks or not _linked(ways, *d.rooms)]


def _linked(ways, a, b) -> bool:
    """Whether a chain of the doors in ``ways`` (a networkx graph of rooms) joins rooms a and b."""
    import networkx as nx

    return ways.has_node(a) and ways.has_node(b) and nx.has_path(ways, a, b)


def _without_twins(doors, reach: float) -> list:
    """``doors`` less each door whose centre lies within ``reach`` times the median door width of a
    wider door between the same two rooms: a piece of that door."""
    median = _median_door_width(doors)
    if reach <= 0 or median is None:
        return doors
    near = reach * median
    kept = []
    for k in sorted((k for k, d in enumerate(doors) if d.kind == "door"), key=lambda k: -doors[k].width):
        d = doors[k]
        if not any(set(doors[j].rooms) == set(d.rooms) and np.hypot(*np.subtract(doors[j].centre, d.centre)) < near
                   for j in kept):
            kept.append(k)
    kept = set(kept)
    return [d for k, d in enumerate(doors) if d.kind != "door" or k in kept]


def _passages(cuts, doors) -> list:
    """An opening of type "passage" at each cut between two parts of a split space that no door
    joins: the way between them is open, so routes go through it."""
    joined = {frozenset(d.rooms) for d in doors if d.kind == "door"}
    return [DoorRegion(centre, width, (a, b), "opening", "passage") for a, b, centre, width in cuts
            if frozenset((a, b)) not in joined]


def _space_nodes(fmap, regions, named, corridor_labels, options) -> dict:
    ids, counts = {}, {"room": 0, "corridor": 0}
    for r in regions:
        kind = "corridor" if r.label in corridor_labels else "room"
        nid = f"{kind}:{counts[kind]}"
        counts[kind] += 1
        ids[r.label] = nid
        name, number, at = named[r.label]
        x, y = at if (at and options.text_centres) else r.centre
        node = {"id": nid, "kind": kind, "x": round(float(x), 2), "y": round(float(y), 2), "name": name,
                "polygon": [[round(float(px), 1), round(float(py), 1)] for px, py in r.polygon],
                "area_px": r.area}
        if number:
            node["number"] = number
        fmap.add_node(node)
    return ids


def _intersection_nodes(fmap, graphs) -> dict:
    inter_ids, k = {}, 0
    for label, g in graphs.items():
        for i, (x, y) in enumerate(g.nodes):
            nid = f"intersection:{k}"
            k += 1
            inter_ids[(label, i)] = nid
            fmap.add_node({"id": nid, "kind": "intersection", "x": round(float(x), 2), "y": round(float(y), 2),
                           "degree": g.degree(i), "corridor_width": round(g.width, 1)})
        for a, b, length, _ in g.edges:
            fmap.add_edge(inter_ids[(label, a)], inter_ids[(label, b)], "trunk", length)
    return inter_ids


def _door_nodes(fmap, doors, ids, corridor_labels, graphs, inter_ids) -> None:
    chains = {label: _chain_points(g) for label, g in graphs.items()}
    along = {}  # (corridor, chain) -> [(position along the chain, door id, door centre)]
    for d in doors:
        nid = add_door_node(fmap, d, ids.__getitem__)
        if d.kind != "door" and d.type != "passage":
            continue
        for r in d.rooms:
            space = fmap.node(ids[r])
            if space["kind"] == "room":
                fmap.add_edge(ids[r], nid, "indoor", float(np.hypot(space["x"] - d.centre[0], space["y"] - d.centre[1])))
            elif r in graphs:
                ends, chain, s = _nearest_intersections(graphs[r], chains[r], d.centre)
                for end in ends:
                    ex, ey = graphs[r].nodes[end]
                    fmap.add_edge(nid, inter_ids[(r, end)], "branch", float(np.hypot(ex - d.centre[0], ey - d.centre[1])))
                along.setdefault((r, chain), []).append((s, nid, d.centre))
    add_along_edges(fmap, along)


def add_along_edges(fmap, placements: dict) -> None:
    """``along`` edges between doors that follow each other along one corridor chain.

    ``placements`` maps a chain to its doors as ``(position along the chain, door id, (x, y))``;
    a chain key of the form ``(corridor, None)`` (a corridor with no chain to follow) joins every
    pair of its doors. A walk from one door to the next down a corridor then takes one edge, not a
    detour to the chain's end and back. Length: the distance along the chain (one walks down the
    corridor's middle, not from wall to wall past each door), or for doors with no chain the
    straight line between them; at least 1 px."""
    for (_, chain), items in placements.items():
        items = sorted(items)
        pairs = list(zip(items, items[1:])) if chain is not None else \
            [(a, b) for i, a in enumerate(items) for b in items[i + 1:]]
        for (sa, a, pa), (sb, b, pb) in pairs:
            if a != b:
                length = abs(sb - sa) if chain is not None else float(np.hypot(pb[0] - pa[0], pb[1] - pa[1]))
                fmap.add_edge(a, b, "along", max(1.0, length))


def _chain_points(g):
    """All of a corridor graph's edge polylines as one (N, 2) array, with each point's edge index
    and its distance along its edge from the edge's start."""
    if not g.edges:
        return None
    polys = [np.asarray(e[3], float).reshape(-1, 2) for e in g.edges]
    points = np.concatenate(polys)
    edge_of = np.repeat(np.arange(len(g.edges)), [len(p) for p in polys])
    arc = np.concatenate([np.r_[0.0, np.cumsum(np.hypot(*np.diff(p, axis=0).T))] for p in polys])
    return points, edge_of, arc


def _nearest_intersections(g, chains, point):
    """The two ends of the corridor chain nearest the door (one if the corridor has one node), that
    chain's index (None when the corridor has no chain) and the door's position along it;
    ``chains`` is :func:`_chain_points` of ``g``."""
    if not g.edges:
        if not g.nodes:
            return [], None, 0.0
        return [int(np.argmin([np.hypot(x - point[0], y - point[1]) for x, y in g.nodes]))], None, 0.0
    points, edge_of, arc = chains
    k = int(np.argmin(np.hypot(*(points - np.asarray(point, float)).T)))
    a, b, _, _ = g.edges[edge_of[k]]
    return ([a] if a == b else [a, b]), int(edge_of[k]), float(arc[k])
