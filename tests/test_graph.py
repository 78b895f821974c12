"""Graph stages on small hand-drawn class maps with known answers."""

from pathlib import Path

import numpy as np
import pytest

from floortopo.classes import DOOR, WALL, WINDOW
from floortopo.errors import InvalidImageError
from floortopo.graph import corridor_graph, denoise, find_doors, label_rooms, name_of, text_role
from floortopo.graph.corridors import Shape, is_corridor, region_shape
from floortopo.graph.rooms import enclosed_fixtures, exterior_mask
from floortopo.graph.topology import GraphOptions, build_map
from floortopo.ocr import TextBox


def two_rooms():
    """Two rooms side by side (x 10..100 and 100..190), a door between them, a window outside."""
    m = np.zeros((120, 200), np.uint8)
    m[10:14, 10:190] = WALL
    m[106:110, 10:190] = WALL
    m[10:110, 10:14] = WALL
    m[10:110, 186:190] = WALL
    m[10:110, 98:102] = WALL
    m[50:75, 98:102] = DOOR
    m[106:110, 30:60] = WINDOW
    return m


def test_label_rooms_four_connectivity_does_not_leak_diagonally():
    free = np.ones((40, 40), bool)
    free[20, :] = False
    free[:, 20] = False
    free[20, 20] = True  # the walls meet only diagonally around this pixel
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False
    labels, regions = label_rooms(free, min_area=10)
    assert len(regions) == 4  # 8-connectivity would have joined them through (20, 20)


def test_label_rooms_drops_outside_and_specks():
    m = two_rooms()
    masks = denoise(m)
    labels, regions = label_rooms(masks.free, min_area=100)
    assert len(regions) == 2
    assert labels[0, 0] == 0 and labels[60, 50] != labels[60, 150]
    for r in regions:
        assert labels[int(r.centre[1]), int(r.centre[0])] == r.label
        assert r.area > 80 * 80


def test_a_margin_round_the_building_is_outside_however_many_figures_it_holds():
    """The strip between a building and the frame lines above and below it, open to the outside
    of the footprint at both ends (CVC-FP's plan 3, whose dimension chains fence it): its dimension
    figures are holes, whose outlines once made it look enclosed (a fifth of its whole outline on
    the footprint's edge, half of its outer one). A room full of furniture, closed by its walls,
    stays a room."""
    free = np.ones((300, 300), bool)
    footprint = np.zeros_like(free)
    footprint[20:280, 20:280] = True
    free[20:24, 20:280] = free[276:280, 20:280] = False  # the frame lines
    free[100:200, 100:104] = free[100:200, 196:200] = free[100:104, 100:200] = free[196:200, 100:200] = False
    for y in range(30, 270, 12):
        for x in (40, 52, 64, 236, 248):  # figures in the margin
            free[y:y + 3, x:x + 3] = False
    for y in range(110, 190, 12):
        for x in range(110, 190, 12):  # furniture in the room
            free[y:y + 3, x:x + 3] = False
    labels, regions = label_rooms(free, min_area=100, footprint=footprint)
    assert labels[60, 150] == 0 and labels[150, 30] == 0
    assert labels[150, 106] != 0 and len(regions) == 1


def test_denoise_measures_thickness_and_seals_cracks():
    m = two_rooms()
    m[30, 98:102] = 0  # a one-pixel crack through the middle wall
    masks = denoise(m)
    assert 3 <= masks.thickness <= 5
    labels, regions = label_rooms(masks.free, min_area=100)
    assert len(regions) == 2


def thin_partition_plan():
    """Thick (10 px) outer walls; a 2 px partition at x 100..102 with a 2 x 20 px door in it (R3D
    draws cupboard doors so); two rooms either side."""
    m = np.zeros((140, 220), np.uint8)
    for x0, y0, x1, y1 in ((10, 10, 210, 20), (10, 120, 210, 130), (10, 10, 20, 130), (200, 10, 210, 130),
                           (100, 20, 102, 120)):
        m[y0:y1, x0:x1] = WALL
    m[60:80, 100:102] = DOOR
    return m


def test_a_long_thin_door_is_kept_and_joins_its_rooms():
    masks = denoise(thin_partition_plan())
    assert masks.thickness >= 9  # the outer walls set the size, so the door is far under thickness ** 2
    labels, regions = label_rooms(masks.free, min_area=100)
    assert len(regions) == 2
    doors = find_doors(masks.door, masks.window, labels, exterior_mask(masks.free))
    assert [set(d.rooms) for d in doors] == [{labels[70, 50], labels[70, 150]}]


def test_a_door_speck_seals_its_wall_gap_instead_of_leaking():
    m = thin_partition_plan()
    m[60:80, 100:102] = WALL
    m[40:44, 100:102] = DOOR  # a 2 x 4 speck: too small and too short for a door
    masks = denoise(m)
    assert not masks.door.any()
    labels, regions = label_rooms(masks.free, min_area=100)
    assert len(regions) == 2 and labels[42, 50] != labels[42, 150]


def test_a_door_crack_far_narrower_than_the_plans_doors_is_no_door_unless_it_is_the_only_way_in():
    """Five rooms in a row joined by three 25 px doors and, into the last, a 6 px one; a second 6 px
    "door" in the first partition (a crack the network left in the wall) is no second way between
    its rooms, but the last room's narrow door is its only way in and stays."""
    m = np.zeros((120, 470), np.uint8)
    m[10:14, 10:460] = WALL
    m[106:110, 10:460] = WALL
    for x in (10, 98, 186, 274, 362, 456):
        m[10:110, x:x + 4] = WALL
    for x in (98, 186, 274):
        m[50:75, x:x + 4] = DOOR
    m[60:66, 362:366] = DOOR
    m[20:26, 98:102] = DOOR
    built = build_map(m)
    doors = built.map.nodes_of("door")
    assert len(doors) == 4 and sorted(d["width"] for d in doors)[0] < 10
    assert built.rooms[63, 300] != built.rooms[63, 400]  # the last room is no part of the one before
    assert len(build_map(m, options=GraphOptions(min_door_share=0)).map.nodes_of("door")) == 5


def test_a_door_marked_beside_an_unbroken_wall_is_the_way_into_the_room_behind_it_but_a_fixture_is_not():
    """Four rooms in a row. The first three are joined by doors in their walls; the last room's door
    is drawn on an unbroken wall line, so the network marks it as a bump on its swing side, in the
    third room against the wall: it joins the two. A washbasin marked the same way against the wall
    between the first two rooms, which a door joins already, and a thin smear along that wall in
    the last room are no doors."""
    m = np.zeros((120, 380), np.uint8)
    m[10:14, 10:370] = WALL
    m[106:110, 10:370] = WALL
    for x in (10, 98, 186, 274, 366):
        m[10:110, x:x + 4] = WALL
    m[50:75, 98:102] = m[50:75, 186:190] = DOOR
    m[40:64, 264:274] = DOOR  # the last room's door, on the third room's side of the wall
    m[80:96, 88:98] = DOOR  # a washbasin against the first partition
    m[70:95, 278:281] = DOOR  # a smear along the same wall in the last room, 3 px deep
    fmap = build_map(m).map
    doors = fmap.nodes_of("door")
    assert len(fmap.nodes_of("room")) == 4 and len(doors) == 3
    marked = [d for d in doors if 264 <= d["x"] < 274 and 40 <= d["y"] < 64]
    assert len(marked) == 1 and len(set(marked[0]["rooms"])) == 2
    assert len(fmap.to_networkx().edges(marked[0]["id"])) == 2  # the last room has its way in
    assert len(build_map(m, options=GraphOptions(through_wall=0)).map.nodes_of("door")) == 2


def test_a_door_split_in_two_is_one_door_but_two_doors_a_room_apart_are_two():
    """Four rooms in a row joined by 25 px doors: the first door is split by a 2 px wall stroke (a
    leaf line the network kept) into two pieces, one door (the wider piece); the last partition has
    two doors 50 px apart, two doors."""
    m = np.zeros((140, 380), np.uint8)
    m[10:14, 10:370] = WALL
    m[126:130, 10:370] = WALL
    for x in (10, 98, 186, 274, 366):
        m[10:130, x:x + 4] = WALL
    m[50:75, 98:102] = DOOR
    m[63:65, 98:102] = WALL  # the stroke across the first door
    m[50:75, 186:190] = DOOR
    m[20:45, 274:278] = m[95:120, 274:278] = DOOR
    doors = build_map(m).map.nodes_of("door")
    assert sorted(round(d["width"]) for d in doors) == [12, 24, 24, 24]
    first = build_map(m, options=GraphOptions(twin_reach=0)).map.nodes_of("door")
    assert sorted(round(d["width"]) for d in first) == [9, 12, 24, 24, 24]


def test_furniture_drawn_closed_is_not_a_room_but_a_doorless_closet_by_the_outer_wall_is():
    m = np.zeros((160, 240), np.uint8)
    m[10:14, 10:230] = m[146:150, 10:230] = WALL
    m[10:150, 10:14] = m[10:150, 226:230] = m[10:150, 118:122] = WALL
    m[60:90, 118:122] = DOOR
    m[50:100, 40:90] = WALL  # a car in the left room: its outline, split by a line into two spaces
    m[54:96, 44:86] = 0
    m[54:96, 64:66] = WALL
    m[14:40, 190:194] = m[40:44, 190:226] = WALL  # a closet in the right room's corner, no door drawn
    topo = build_map(m)
    rooms = [n for n in topo.map.nodes if n["kind"] in ("room", "corridor")]
    assert len(rooms) == 3
    assert topo.rooms[75, 50] == topo.rooms[75, 75] == 0  # the car's two insides
    assert topo.rooms[25, 210] not in (0, topo.rooms[100, 170])  # the closet stays a space of its own


def test_offices_drawn_closed_along_a_corridor_are_rooms_not_furniture():
    """An evacuation plan's way of drawing: a corridor with an entrance, and below it a row of five
    offices drawn closed, no doors, against an outer wall thicker than the rule looks across. Each
    office touches the corridor only, as a car in its garage touches its garage; but together they
    take three quarters of the corridor's area, and furniture is smaller than half its room."""
    m = np.zeros((150, 440), np.uint8)
    m[10:24, 10:430] = m[110:124, 10:430] = m[10:124, 10:24] = m[10:124, 416:430] = WALL
    m[10:24, 200:230] = DOOR  # the entrance
    m[70:74, 24:416] = WALL  # the corridor's lower wall
    for x in (100, 178, 256, 336):
        m[74:110, x:x + 4] = WALL
    topo = build_map(m)
    offices = {int(topo.rooms[90, x]) for x in (60, 140, 215, 295, 375)}
    assert 0 not in offices and len(offices) == 5
    assert topo.rooms[45, 200] not in offices
    masks = denoise(m)
    labels, regions = label_rooms(masks.free, min_area=100)
    outside = exterior_mask(masks.free)
    doors = find_doors(masks.door, masks.window, labels, outside)
    as_furniture = enclosed_fixtures(labels, regions, doors, outside, reach=masks.thickness + 2, max_share=1.0)
    assert {int(labels[90, x]) for x in (60, 140, 215, 295, 375)} <= as_furniture  # the rule without the share


def test_a_closet_behind_its_door_is_a_room_though_a_speck_of_its_size_is_not():
    """A room floor of 600 px, and a 440 px closet in each of two rooms: the left one has a door
    into its room, the right one none; and a 40 x 6 px sliver behind a door 40 px wide, far too
    shallow for its door."""
    m = np.zeros((160, 240), np.uint8)
    m[10:14, 10:230] = m[146:150, 10:230] = WALL
    m[10:150, 10:14] = m[10:150, 226:230] = m[10:150, 118:122] = WALL
    m[60:90, 118:122] = DOOR
    m[14:36, 34:38] = m[36:40, 14:38] = WALL  # left closet, 20 x 22 px inside
    m[16:34, 34:38] = DOOR
    m[14:36, 202:206] = m[36:40, 202:226] = WALL  # right closet, no door
    m[140:146, 150:190] = 0
    m[136:140, 150:190] = DOOR  # a "door" 40 px wide onto a sliver 6 px deep
    m[136:146, 146:150] = m[136:146, 190:194] = WALL
    floor = GraphOptions(min_room_area=600)
    topo = build_map(m, options=floor)
    closet, big = topo.rooms[25, 24], topo.rooms[80, 60]
    assert closet not in (0, big)
    assert topo.rooms[25, 214] in (0, topo.rooms[80, 170])
    assert topo.rooms[143, 170] in (0, topo.rooms[80, 170])
    assert len(topo.map.nodes_of("room")) + len(topo.map.nodes_of("corridor")) == 3
    door_rooms = [sorted(d["rooms"]) for d in topo.map.nodes_of("door")]
    assert len(door_rooms) == 2  # the closet's door and the door between the rooms
    assert build_map(m, options=GraphOptions(min_room_area=600, closet_fraction=1.0)).rooms[25, 24] in (0, big)


def rooms_through_an_opening(gap: int):
    """Two rooms (x 14..148 and 152..286, y 14..146) whose wall has an opening ``gap`` px high and no
    door drawn in it; an entrance 30 px wide in the bottom wall gives the plan's door width."""
    m = np.zeros((160, 300), np.uint8)
    m[10:14, 10:290] = m[146:150, 10:290] = WALL
    m[10:150, 10:14] = m[10:150, 286:290] = m[10:150, 148:152] = WALL
    m[70:70 + gap, 148:152] = 0
    m[146:150, 60:90] = DOOR
    return m


def test_rooms_run_together_through_a_doorway_wide_opening_are_split_and_joined_by_a_passage():
    from floortopo.mapschema import validate
    from floortopo.navigation import route

    topo = build_map(rooms_through_an_opening(24))
    left, right = topo.rooms[80, 60], topo.rooms[80, 220]
    assert 0 not in (left, right) and left != right
    spaces = topo.map.nodes_of("room") + topo.map.nodes_of("corridor")
    assert len(spaces) == 2
    passages = [n for n in topo.map.nodes_of("opening") if n["type"] == "passage"]
    assert len(passages) == 1 and sorted(passages[0]["rooms"]) == sorted(n["id"] for n in spaces)
    assert 146 <= passages[0]["x"] <= 154 and 70 <= passages[0]["y"] <= 94 and 20 <= passages[0]["width"] <= 28
    validate(topo.map.to_dict())
    by_x = sorted(spaces, key=lambda n: n["x"])
    walk = route(topo.map, by_x[0]["id"], by_x[1]["id"])
    assert passages[0]["id"] in walk.path
    assert [s.text for s in walk.steps][:2] == ["Leave the unnamed room through the opening.",
                                               "Go through the opening into the unnamed room."]
    one = build_map(rooms_through_an_opening(24), options=GraphOptions(neck_fraction=0))
    assert len(one.map.nodes_of("room") + one.map.nodes_of("corridor")) == 1


def test_a_space_over_the_neck_box_is_split_at_a_coarser_grain_and_loses_no_pixel(monkeypatch):
    """The two rooms above drawn four times larger, with the neck box made small enough that their
    joined space is parted at a quarter of its size (as an open-plan floor of a 65 MP sheet is): the
    same two rooms and passage, every pixel of the space in one of them."""
    import cv2

    from floortopo.graph import rooms

    m = cv2.resize(rooms_through_an_opening(24), None, fx=4, fy=4, interpolation=cv2.INTER_NEAREST)
    monkeypatch.setattr(rooms, "NECK_BOX", 50_000)
    topo = build_map(m)
    left, right = topo.rooms[320, 240], topo.rooms[320, 880]
    assert 0 not in (left, right) and left != right
    assert len(topo.map.nodes_of("room") + topo.map.nodes_of("corridor")) == 2
    inside = np.zeros(m.shape, bool)
    inside[60:582, 60:590] = inside[60:582, 610:1142] = inside[290:370, 590:610] = True
    assert np.isin(topo.rooms[inside], [left, right]).all()
    passage, = [n for n in topo.map.nodes_of("opening") if n["type"] == "passage"]
    assert 584 <= passage["x"] <= 616 and 280 <= passage["y"] <= 376 and 80 <= passage["width"] <= 112


def test_a_room_round_a_desk_is_one_room_but_two_breaks_in_one_wall_still_split():
    """A desk (a closed outline 30 px thick) in the middle of one room leaves a doorway-wide gap on
    either side of it: the two halves meet on both sides, so it is one room round the desk. Two
    breaks in the wall between two rooms leave only a wall-thick piece between them: two rooms."""
    m = np.zeros((160, 300), np.uint8)
    m[10:14, 10:290] = m[146:150, 10:290] = WALL
    m[10:150, 10:14] = m[10:150, 286:290] = WALL
    m[146:150, 60:90] = DOOR  # an entrance: the plan's door width, 30 px
    m[36:124, 140:170] = WALL  # the desk's outline, open inside
    m[40:120, 144:166] = 0
    desk = build_map(m)
    assert len(desk.map.nodes_of("room") + desk.map.nodes_of("corridor")) == 1
    broken = rooms_through_an_opening(0)
    broken[40:62, 148:152] = broken[100:122, 148:152] = 0  # two 22 px breaks, one wall piece between
    topo = build_map(broken)
    assert len(topo.map.nodes_of("room") + topo.map.nodes_of("corridor")) == 2
    assert topo.rooms[80, 60] != topo.rooms[80, 220]


def test_an_opening_as_wide_as_the_rooms_and_a_plan_without_doors_are_not_split():
    wide = build_map(rooms_through_an_opening(70))  # a U-shaped room: its bend is no neck
    assert len(wide.map.nodes_of("room") + wide.map.nodes_of("corridor")) == 1
    doorless = rooms_through_an_opening(24)
    doorless[doorless == DOOR] = WALL  # no door gives a doorway's width
    assert len(build_map(doorless).map.nodes_of("room") + build_map(doorless).map.nodes_of("corridor")) == 1


def margin_plan():
    """Two rooms in 10 px walls with a door between them; a balcony fenced by a 3 px railing behind
    a door in the outer wall; under the building a dashed 2 px dimension line whose extension lines
    run up to the wall, so the strip between them closes only over the dashes' gaps."""
    m = np.zeros((300, 400), np.uint8)
    m[20:30, 20:300] = m[170:180, 20:300] = WALL
    m[20:180, 20:30] = m[20:180, 290:300] = m[20:180, 155:165] = WALL
    m[80:120, 155:165] = DOOR
    m[40:43, 300:370] = m[140:143, 300:370] = m[40:143, 367:370] = WALL
    m[70:110, 290:300] = DOOR
    for x in range(20, 300, 24):
        m[240:242, x:x + 16] = WALL
    for x in (20, 155, 298):
        m[180:250, x:x + 2] = WALL
    return m


def test_a_margin_fenced_by_dimension_lines_is_outside_but_a_railed_balcony_is_a_room():
    m = margin_plan()
    fenced = build_map(m, options=GraphOptions(margin_stroke=0))
    assert fenced.rooms[210, 80] != 0  # without the rule the strip is a space (two, at the extension line)
    topo = build_map(m)
    assert topo.rooms[210, 80] == 0 and topo.rooms[210, 220] == 0
    left, right, balcony = topo.rooms[100, 80], topo.rooms[100, 220], topo.rooms[90, 330]
    assert len({left, right, balcony} - {0}) == 3
    assert len(topo.map.nodes_of("room") + topo.map.nodes_of("corridor")) == 3
    assert len(topo.map.nodes_of("door")) == 2
    m[20:30, 60:80] = 0  # a stretch of outer wall missed: the room is closed over it, and kept
    missed = build_map(m)
    assert missed.rooms[100, 80] != 0 and missed.rooms[210, 80] == 0


def test_a_car_in_the_room_is_no_room_though_its_outline_has_a_gap_but_a_closet_in_the_corner_is():
    """Two rooms with a door between them; in the left one a car, drawn as a closed outline split by
    its windscreen, with a gap in its side read as a door; in the right one's corner a closet whose
    door opens into the room."""
    m = np.zeros((200, 300), np.uint8)
    m[10:14, 10:290] = m[186:190, 10:290] = WALL
    m[10:190, 10:14] = m[10:190, 286:290] = m[10:190, 148:152] = WALL
    m[80:110, 148:152] = DOOR
    m[186:190, 60:90] = DOOR
    m[60:140, 50:54] = m[60:140, 96:100] = m[60:64, 50:100] = m[136:140, 50:100] = m[98:102, 50:100] = WALL
    m[110:130, 50:54] = DOOR
    m[14:60, 236:240] = m[56:60, 236:286] = WALL
    m[20:50, 236:240] = DOOR
    with_car = build_map(m, options=GraphOptions(island_share=0))
    assert with_car.rooms[80, 75] != 0 and len(with_car.map.nodes_of("door")) == 3
    topo = build_map(m)
    assert topo.rooms[80, 75] == 0 and topo.rooms[120, 75] == 0
    closet, left, right = topo.rooms[30, 260], topo.rooms[160, 75], topo.rooms[160, 220]
    assert len({closet, left, right} - {0}) == 3
    assert len(topo.map.nodes_of("room") + topo.map.nodes_of("corridor")) == 3
    assert sorted(len(d["rooms"]) for d in topo.map.nodes_of("door")) == [2, 2]
    named = build_map(m, texts=[box("Kitchen", 60, 70, 90, 80)])  # a named space in a room is a room
    assert named.rooms[75, 75] != 0 and named.rooms[120, 75] == 0


def test_rooms_in_the_core_a_corridor_loops_round_are_rooms_not_islands():
    """A ring corridor round a core of eight rooms, each opening onto it and each under a fifth of
    its area (CMU Gates' labs and toilets): a corridor is no host for islands."""
    m = np.zeros((260, 1240), np.uint8)
    m[10:14, 10:1230] = m[246:250, 10:1230] = m[10:250, 10:14] = m[10:250, 1226:1230] = WALL
    m[54:58, 54:1186] = m[202:206, 54:1186] = m[54:206, 54:58] = m[54:206, 1182:1186] = WALL
    xs = np.linspace(54, 1182, 9).astype(int)
    for a, b in zip(xs[:-1], xs[1:]):
        m[54:206, b:b + 4] = WALL
        m[54:58, a + 40:a + 70] = DOOR
    m[246:250, 600:630] = DOOR
    topo = build_map(m)
    assert len(topo.map.nodes_of("corridor")) == 1 and len(topo.map.nodes_of("room")) == 8
    assert len(topo.map.nodes_of("door")) == 8


def test_pockets_that_outnumber_the_rooms_are_still_not_rooms():
    """A 4 MP building of two rooms with five 169 px pockets astride the wall between them (as a
    scan's window symbols leave in a wall): more pockets than rooms beat the median rule, and
    each touches two rooms, so it is no piece of furniture; under 1e-4 of the footprint they are
    specks all the same."""
    m = np.zeros((2000, 2000), np.uint8)
    for x0, y0, x1, y1 in ((5, 5, 1995, 9), (5, 1991, 1995, 1995), (5, 5, 9, 1995), (1991, 5, 1995, 1995),
                           (623, 9, 627, 1991)):
        m[y0:y1, x0:x1] = WALL
    m[600:640, 623:627] = DOOR
    for k in range(5):
        y = 100 + 200 * k
        m[y:y + 19, 615:634] = WALL
        m[y + 3:y + 16, 618:631] = 0
    spaces = lambda fmap: len(fmap.nodes_of("room")) + len(fmap.nodes_of("corridor"))  # noqa: E731
    assert spaces(build_map(m).map) == 2
    assert spaces(build_map(m, options=GraphOptions(footprint_fraction=0)).map) == 7


def test_find_doors_joins_the_two_rooms_and_window_faces_outside():
    masks = denoise(two_rooms())
    labels, regions = label_rooms(masks.free, min_area=100)
    doors = find_doors(masks.door, masks.window, labels, exterior_mask(masks.free))
    kinds = sorted((d.kind, d.type) for d in doors)
    assert kinds == [("door", None), ("opening", "window")]
    door = next(d for d in doors if d.kind == "door")
    assert set(door.rooms) == {labels[60, 50], labels[60, 150]}
    assert 24 <= door.width <= 27
    window = next(d for d in doors if d.kind == "opening")
    assert window.rooms == (labels[60, 50],)


def band(shape, boxes):
    m = np.zeros(shape, bool)
    for x0, y0, x1, y1 in boxes:
        m[y0:y1, x0:x1] = True
    return m


@pytest.mark.parametrize("boxes, ends, corners, junctions", [
    ([(20, 100, 380, 140)], 2, 0, 0),  # I
    ([(20, 100, 220, 140), (180, 100, 220, 380)], 2, 1, 0),  # L
    ([(20, 100, 380, 140), (180, 100, 220, 380)], 3, 0, 1),  # T
    ([(20, 180, 380, 220), (180, 20, 220, 380)], 4, 0, 1),  # +
])
def test_corridor_graph_shapes(boxes, ends, corners, junctions):
    g = corridor_graph(band((400, 400), boxes))
    degrees = sorted(g.degree(i) for i in range(len(g.nodes)))
    assert degrees.count(1) == ends
    assert degrees.count(2) == corners
    assert sum(d >= 3 for d in degrees) == junctions
    assert 36 <= g.width <= 44
    for a, b, length, poly in g.edges:
        assert length >= np.hypot(*np.subtract(g.nodes[a], g.nodes[b])) - 1e-6


def test_corridor_graph_dead_ends_sit_half_a_width_from_the_end():
    g = corridor_graph(band((200, 400), [(20, 80, 380, 120)]))
    xs = sorted(x for x, _ in g.nodes)
    assert abs(xs[0] - 40) <= 12 and abs(xs[-1] - 360) <= 12


def test_corridor_graph_loop_has_four_corners():
    ring = band((400, 400), [(40, 40, 360, 80), (40, 320, 360, 360), (40, 40, 80, 360), (320, 40, 360, 360)])
    g = corridor_graph(ring)
    assert len(g.nodes) == 4 and all(g.degree(i) == 2 for i in range(4))
    for x, y in g.nodes:
        assert min(abs(x - 60), abs(x - 340)) <= 10 and min(abs(y - 60), abs(y - 340)) <= 10


def test_corridor_graph_loop_with_entrance_stub_keeps_all_corners():
    ring = band((700, 1000), [(280, 260, 940, 300), (280, 575, 940, 615), (280, 260, 320, 615), (900, 260, 940, 615),
                              (60, 417, 300, 457)])
    g = corridor_graph(ring)
    degrees = sorted(g.degree(i) for i in range(len(g.nodes)))
    assert degrees == [1, 2, 2, 2, 2, 3]


def test_corridor_graph_ends_a_wide_main_corridor_in_one_node_not_a_fork():
    # a 60-px main corridor crossed by a longer 34-px one (the region's typical width), with an entrance
    # notch in its end wall: the skeleton forks into the notch on a spur longer than 34 px
    g = corridor_graph(band((500, 900), [(20, 233, 880, 267), (420, 20, 480, 480), (420, 17, 434, 20)]))
    assert 30 <= g.width <= 38
    ends = sorted((round(y), round(x)) for i, (x, y) in enumerate(g.nodes) if g.degree(i) == 1)
    assert len(g.nodes) == 5 and len(ends) == 4
    top, bottom = ends[0], ends[-1]
    for y, x in (top, bottom):  # the main corridor's ends, on its centre line, half its width in
        assert abs(x - 450) <= 12
    assert abs(top[0] - 50) <= 16 and abs(bottom[0] - 450) <= 16


@pytest.mark.parametrize("extra, nodes", [
    # a room the corridor leaked into through a missed door (34 px wide): no nodes in it
    ([(400, 267, 434, 275), (340, 275, 520, 440)], [(35, 248), (863, 247)]),
    ([(400, 267, 434, 275), (360, 275, 480, 500)], [(35, 248), (863, 247)]),
    # a main corridor twice as wide as the long one it meets, and four times as long as it is wide
    ([(410, 267, 490, 580)], [(35, 248), (449, 268), (447, 540), (863, 247)]),
])
def test_corridor_graph_cuts_rooms_leaked_into_but_keeps_wide_corridors(extra, nodes):
    g = corridor_graph(band((600, 900), [(20, 233, 880, 267), *extra]))
    found = sorted(g.nodes)
    assert len(found) == len(nodes)
    for (x, y), (tx, ty) in zip(found, sorted(nodes)):
        assert np.hypot(x - tx, y - ty) <= 12


def test_corridor_graph_puts_no_corner_in_a_straight_corridor_with_a_doorway_pocket():
    # a straight corridor 1 degree off level, as the classical segmenter found it in synthetic hospital
    # plan seed 9500 #36 (truth: two dead ends); a doorway 12 px deep and 36 px long leaves a pocket
    # in its side, into which the skeleton grew a spur that the merging turned into a corner
    data = np.load(Path(__file__).parent / "data" / "corridor_doorway_pocket.npz")
    mask = np.unpackbits(data["bits"])[:np.prod(data["shape"])].reshape(data["shape"]).astype(bool)
    g = corridor_graph(mask)
    assert sorted(g.degree(i) for i in range(len(g.nodes))) == [1, 1]
    assert sorted(round(x) for x, _ in g.nodes) == [pytest.approx(15, abs=12), pytest.approx(1100, abs=12)]


def test_corridor_graph_empty():
    assert corridor_graph(np.zeros((10, 10), bool)).nodes == []


@pytest.mark.parametrize("text, role", [
    ("4.50 x 2.08m", "dimension"), ("14'9\" x 6'10\"", "dimension"), ("13'10° × 22'7*", "dimension"),
    ("120 sq ft", "area"), ("9.4 m2", "area"), ("2504A", "number"), ("Ward 3", "name"), ("X-Ray", "name"),
    ("Corridor 2600", "name"), ("3.50", "measure"),
    # estate agents print metric sizes with imperial ones in brackets, or imperial alone in brackets
    ("3.66m x 3.20m (12'0\" x 10'6\")", "dimension"), ("(12'8\"x11'2\")", "dimension"), ("Bedroom (2)", "name"),
])
def test_text_roles(text, role):
    assert text_role(text) == role


def box(text, x0, y0, x1, y1):
    return TextBox(text, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), 0.99)


def test_name_of_joins_lines_and_skips_dimensions():
    name, number, at = name_of([box("Nurse", 100, 100, 140, 112), box("Station", 96, 115, 144, 127),
                                box("3.20 x 4.10m", 90, 131, 150, 140), box("2504A", 104, 86, 136, 96)])
    assert name == "Nurse Station" and number == "2504A"
    assert 100 < at[1] < 127
    assert name_of([box("2310", 0, 0, 30, 10)])[0] == "2310"
    assert name_of([box("4.5 x 3m", 0, 0, 30, 10)]) == (None, None, None)


def test_names_in_any_script_name_rooms():
    """Names printed in Chinese, Japanese, Korean, Cyrillic or Greek are names, as Latin ones are
    (only marks with no letter of any script are OCR debris); two CJK characters make a word."""
    for text in ("备勤值班", "厨房", "会議室", "회의실", "Кухня", "Σαλόνι"):
        assert name_of([box(text, 100, 100, 160, 114)])[0] == text, text
    assert name_of([box("—·—", 100, 100, 160, 114)]) == (None, None, None)
    from floortopo.graph.semantic import separate_names

    kept, _ = separate_names([box("厨房", 100, 100, 130, 114), box("客厅", 300, 100, 330, 114)], gap=2.0)
    assert len(kept) == 2


def test_cjk_characters_on_a_plan_printed_in_latin_letters_are_stray():
    """OCR's Chinese model reads hatching as 米米 on an English plan: no name there; on a plan that
    prints CJK names beside Latin door codes, the CJK names stand."""
    from floortopo.graph.semantic import stray_script

    english = [box(t, 0, 0, 40, 10) for t in ("Kitchen", "Bedroom 2", "Living Room", "米米", "Bath")]
    assert [t.text for t in stray_script(english)] == ["米米"]
    chinese = [box(t, 0, 0, 40, 10) for t in ("备勤值班", "备勤值班", "烟道", "KD2", "M1021", "C1818", "KD2x2")]
    assert stray_script(chinese) == []


def test_numbers_printed_three_times_or_more_number_no_room():
    """Door and window type codes (M0921 on every such door) and door widths repeat over a plan;
    a room's number is its own, so a number printed once or twice stands."""
    from floortopo.graph.semantic import repeated_numbers

    texts = [box(t, 0, 0, 40, 10) for t in ("M0921", "M0921", "M0921", "2504A", "2504A", "C1818", "80", "80", "80",
                                            "Kitchen", "Kitchen", "Kitchen")]
    assert [t.text for t in repeated_numbers(texts)] == ["M0921", "M0921", "M0921", "80", "80", "80"]


def test_corridor_rules():
    long_thin = Shape(width=50, elongation=12)
    square = Shape(width=150, elongation=1.2)
    assert is_corridor(None, long_thin, doors=5)
    assert not is_corridor(None, square, doors=1)  # an unnamed store room
    assert is_corridor("Corridor 2600", square, doors=1)  # named corridors are corridors
    assert not is_corridor("Radiology", Shape(width=60, elongation=5), doors=5)
    # far longer and thinner than any room: a room merged into a corridor lent it its name
    assert is_corridor("Radiology", Shape(width=40, elongation=30), doors=7)
    assert not is_corridor("Canteen", Shape(width=40, elongation=30), doors=3)  # furniture makes rings
    assert is_corridor("Carridor 5400", square, doors=1)  # an OCR slip is still a corridor
    assert is_corridor("2600", long_thin, doors=4)  # a bare number is no room name
    shape = region_shape(band((100, 400), [(10, 30, 390, 70)]))
    assert 36 <= shape.width <= 44 and shape.elongation > 8


def test_build_map_on_hand_drawn_plan():
    topo = build_map(two_rooms(), [box("Office", 40, 50, 70, 60)])
    m = topo.map
    assert len(m.nodes_of("room")) == 2 and len(m.nodes_of("door")) == 1
    assert len(m.nodes_of("opening")) == 1
    names = {n["name"] for n in m.nodes_of("room")}
    assert names == {"Office", None}
    indoor = [e for e in m.edges if e["kind"] == "indoor"]
    assert len(indoor) == 2


def test_build_map_rejects_bad_class_maps():
    with pytest.raises(InvalidImageError, match="class map"):
        build_map(np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(InvalidImageError, match="0..3"):
        build_map(np.full((4, 4), 7, np.uint8))


def test_build_map_without_rooms_is_empty():
    topo = build_map(np.zeros((50, 50), np.uint8))
    assert topo.map.nodes == [] and topo.map.edges == []


@pytest.mark.parametrize("raw, clean", [("Sta Room [O", "Sta Room"), ("Treatment 26...8.", "Treatment"),
                                        ("0ffice 1", "Office 1"), ("Bay m2", "Bay"), ("Ward 3", "Ward 3"),
                                        ("X-Ray", "X-Ray"), ("Bay 12A", "Bay 12A"),
                                        ("W2ard 1", "Ward 1"), ("Exam_2", "Exam 2")])
def test_ocr_debris_is_cleaned_from_names(raw, clean):
    from floortopo.graph.semantic import clean_words

    assert clean_words(raw) == clean


def test_reread_enlarges_regions_and_maps_boxes_back():
    from floortopo.ocr.base import OcrBackend, merge_texts

    class Fixed(OcrBackend):
        def _read(self, rgb):
            h, w = rgb.shape[:2]
            return [TextBox("Lift", ((w / 4, h / 4), (w / 2, h / 4), (w / 2, h / 2), (w / 4, h / 2)), 0.9)]

    (b,) = Fixed().read_region(np.zeros((400, 400, 3), np.uint8), (100, 200, 180, 260), scale=2.0)
    assert b.bounds == pytest.approx((120, 215, 140, 230))
    kept = merge_texts([b], [box("Lift", 121, 215, 140, 230), box("WC", 300, 300, 320, 310)])
    assert [k.text for k in kept] == ["Lift", "WC"]
    dim = box("1.67 x 3.35m", 100, 309, 170, 326)  # a name re-read enlarged overlaps the line under it
    kept = merge_texts([dim], [box("Lift", 122, 300, 145, 316), box("1.67x3.35m", 101, 309, 169, 325)])
    assert [k.text for k in kept] == ["1.67 x 3.35m", "Lift"]


def test_regions_are_reread_on_one_sheet_and_mapped_back():
    """Three dark labels in three regions: one read of one sheet finds each, back where it was."""
    import cv2

    from floortopo.ocr.base import OcrBackend

    class Blobs(OcrBackend):  # reads every dark blob as one word
        calls = 0

        def _read(self, rgb):
            Blobs.calls += 1
            n, _, stats, _ = cv2.connectedComponentsWithStats((rgb[:, :, 0] < 100).astype(np.uint8))
            return [TextBox(f"w{int(x)}", ((x, y), (x + w, y), (x + w, y + h), (x, y + h)), 0.9)
                    for x, y, w, h, _ in stats[1:]]

    plan = np.full((600, 900, 3), 255, np.uint8)
    labels = [(120, 200, 40, 12), (500, 100, 30, 10), (700, 450, 60, 14)]
    for x, y, w, h in labels:
        plan[y:y + h, x:x + w] = 0
    regions = [(100, 180, 200, 240), (480, 80, 560, 140), (650, 400, 820, 500)]
    found = Blobs().read_regions(plan, regions, scale=2.0)
    assert Blobs.calls == 1
    got = sorted(b.bounds for b in found)
    want = sorted((float(x), float(y), float(x + w), float(y + h)) for x, y, w, h in labels)
    assert np.allclose(got, want, atol=1.0), (got, want)
    assert Blobs().read_regions(plan, []) == []


def test_misread_figures_do_not_join_a_name():
    name, _, _ = name_of([box("Nurse", 100, 100, 140, 112), box("Station", 96, 115, 144, 127),
                          box("39 55gt", 100, 130, 140, 140)])
    assert name == "Nurse Station"


def test_a_number_read_apart_joins_the_name_beside_or_under_it():
    assert name_of([box("Exam", 100, 100, 140, 112), box("1", 146, 100, 152, 112)])[0] == "Exam 1"
    assert name_of([box("Bay", 100, 100, 130, 112), box("2", 112, 116, 118, 128)])[0] == "Bay 2"
    far = name_of([box("Exam", 100, 100, 140, 112), box("1", 300, 200, 306, 212), box("2.4", 100, 300, 120, 312)])
    assert far[0] == "Exam"


def turned_box(text, cx, cy, length, height, degrees):
    """A text box of ``length`` x ``height`` px centred at (cx, cy), its reading direction turned
    ``degrees`` anticlockwise on the page (90: upright, read from the bottom up)."""
    a = np.radians(degrees)
    u, n = np.array([np.cos(a), -np.sin(a)]), np.array([np.sin(a), np.cos(a)])
    c = np.array([cx, cy], float)
    corners = [c + su * length / 2 * u + sn * height / 2 * n for su, sn in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    return TextBox(text, tuple(map(tuple, corners)), 0.99)


def test_name_words_read_as_separate_boxes_join_in_reading_order():
    # one line read as two boxes (given right word first); hand lettering spaces words widely
    assert name_of([box("Room", 675, 1725, 781, 1772), box("Baggage", 482, 1722, 660, 1780)])[0] == "Baggage Room"
    assert name_of([box("Passage", 1385, 2051, 1549, 2109), box("Trucking", 1109, 2050, 1284, 2109)])[0] == \
        "Trucking Passage"
    # upright words in one column read from the bottom up; upright lines stack left to right
    column = [turned_box(w, 1000, y, 110, 50, 90) for w, y in (("Concourse", 1050), ("Traction", 1190), ("West", 1330))]
    assert name_of(column)[0] == "West Traction Concourse"
    assert name_of([turned_box("Toilets", 1740, 1800, 120, 40, 90), turned_box("Men's", 1695, 1800, 100, 40, 90)])[0] \
        == "Men's Toilets"
    # a scan a few degrees askew: lines still stack in order, their slants differing
    askew = [turned_box("Facilities", 2235, 1971, 172, 53, -2.7), turned_box("Mail", 2245, 1919, 96, 60, 3.0)]
    assert name_of(askew)[0] == "Mail Facilities"
    # lines further apart than a line's height, or words far apart, stay apart: the larger wins
    assert name_of([box("Waiting Room", 100, 100, 300, 140), box("Shop", 100, 230, 160, 270)])[0] == "Waiting Room"
    assert name_of([box("Kitchen", 100, 100, 240, 140), box("Store", 400, 100, 480, 140)])[0] == "Kitchen"
    # lines far apart are two names, whichever way the largest line reads
    hall = [turned_box("West Traction Concourse", 1000, 1200, 420, 56, 90), box("Ticket", 1258, 1063, 1391, 1131),
            box("Steam Concourse", 1184, 1680, 1457, 1738)]
    assert name_of(hall)[0] == "West Traction Concourse"
    # two lines read close enough to overlap are still two lines, top first
    assert name_of([box("Roam", 63, 203, 90, 217), box("Seminar", 57, 197, 95, 210)])[0] == "Seminar Roam"


def _corridor_with_gap(room_behind: bool):
    """A horizontal corridor (label 1, rows 40-60) with a 20-px bridged gap in its top wall at
    x 100-120 leading to label 2: a room reaching past both ends of the gap, or a corridor stub
    as wide as the gap."""
    from floortopo.graph.doors import DoorRegion

    labels = np.zeros((100, 300), np.int32)
    labels[40:60, 10:290] = 1
    if room_behind:
        labels[5:36, 60:200] = 2
    else:
        labels[5:36, 100:120] = 2
    crop = np.zeros((4, 20), bool)
    crop[:] = True
    return labels, DoorRegion((110.0, 38.0), 20.0, (1, 2), "door", None, (36, 100, crop))


def test_a_gap_the_walls_go_on_from_is_a_corridor_cut_not_a_door():
    from floortopo.graph.corridors import _continues_through

    labels, door = _corridor_with_gap(room_behind=False)
    assert _continues_through(labels, door, 2)
    assert not _continues_through(labels, door, 1)  # the corridor runs on along the gap
    labels, door = _corridor_with_gap(room_behind=True)
    assert not _continues_through(labels, door, 2) and not _continues_through(labels, door, 1)


@pytest.mark.parametrize("entrance", [False, True])
def test_a_wide_unnamed_space_cut_off_a_corridor_joins_it_when_it_leads_outside(entrance):
    # a 34-px corridor (label 1) and a 70-px unnamed stub off it (label 2), a gap as wide as the
    # stub bridged between them; a stub that wide is a room unless the building's entrance is in it
    from floortopo.graph.corridors import merge_corridor_pieces
    from floortopo.graph.doors import DoorRegion
    from floortopo.graph.rooms import describe_region

    labels = np.zeros((260, 600), np.int32)
    labels[200:234, 10:590] = 1
    labels[40:196, 200:270] = 2
    mouth = DoorRegion((235.0, 198.0), 70.0, (1, 2), "door", None, (196, 200, np.ones((4, 70), bool)))
    doors = [mouth]
    if entrance:
        doors.append(DoorRegion((235.0, 38.0), 60.0, (2,), "opening", "entrance", (36, 205, np.ones((4, 60), bool))))
    regions = [describe_region(labels, k) for k in (1, 2)]
    names = {1: (None, None, None), 2: (None, None, None)}
    corridors = {1}
    merge_corridor_pieces(labels, regions, doors, names, corridors)
    assert (mouth in doors) is not entrance
    assert set(np.unique(labels)) == ({0, 1} if entrance else {0, 1, 2})


def _merged_beside_a_closet(third: tuple, third_door: tuple, **options):
    """A 34-px corridor (label 1) with a 100 x 16 px closet off it (label 2) behind a front door as
    wide as the closet, and a third space (label 3, rows and columns ``third``) behind a door
    ``third_door`` ((x, y) centre, width, rooms, top row, left column); merge_corridor_pieces run on
    them. Returns (labels, the front door, the third door, the doors left)."""
    from floortopo.graph.corridors import merge_corridor_pieces
    from floortopo.graph.doors import DoorRegion
    from floortopo.graph.rooms import describe_region

    labels = np.zeros((260, 600), np.int32)
    labels[200:234, 10:590] = 1
    labels[180:196, 200:300] = 2
    labels[third] = 3
    front = DoorRegion((250.0, 198.0), 100.0, (1, 2), "door", None, (196, 200, np.ones((4, 100), bool)))
    centre, width, rooms, y0, x0 = third_door
    other = DoorRegion(centre, width, rooms, "door", None, (y0, x0, np.ones((4, int(width)), bool)))
    doors = [front, other]
    regions = [describe_region(labels, k) for k in (1, 2, 3)]
    merge_corridor_pieces(labels, regions, doors, {k: (None, None, None) for k in (1, 2, 3)}, {1}, **options)
    return labels, front, other, doors


@pytest.mark.parametrize("recess", [1.0, 0.0])
def test_a_closet_along_a_corridor_behind_a_front_as_wide_as_it_stays_a_room(recess):
    """The closet's front door is as wide as the closet (bifold doors): walls go on from both ends
    of it, as at a corridor's end cut off, but the closet reaches back less than its door is wide;
    a 34-px stub reaching 96 px back through a door as wide as it is the corridor's end.
    ``recess=0`` turns the closet rule off."""
    stub = (slice(100, 196), slice(450, 484))
    labels, front, cut, doors = _merged_beside_a_closet(stub, ((467.0, 198.0), 34.0, (1, 3), 196, 450), recess=recess)
    assert 3 not in labels and cut not in doors  # the corridor's end joins it either way
    assert (2 in labels) is (recess > 0) and (front in doors) is (recess > 0)


def test_a_doorways_pocket_with_a_door_on_each_face_joins_the_corridor():
    """The same shallow rectangle off the corridor, but with a second door on its far face into a
    room: the pocket between the two faces of an outlined wall in a doorway, not a closet."""
    room = (slice(60, 176), slice(150, 350))
    labels, front, back, doors = _merged_beside_a_closet(room, ((250.0, 178.0), 100.0, (2, 3), 176, 200))
    assert 2 not in labels and front not in doors and back.rooms == (1, 3)


def test_fill_small_holes_matches_skimage_remove_small_holes_on_random_masks():
    from skimage.morphology import remove_small_holes

    from floortopo.raster import fill_small_holes

    rng = np.random.default_rng(0)
    for _ in range(50):
        mask = rng.random((40, 50)) < rng.uniform(0.3, 0.9)
        size = int(rng.integers(0, 30))
        assert np.array_equal(fill_small_holes(mask, size), remove_small_holes(mask, max_size=size))


@pytest.mark.parametrize("path", [
    [(5, x) for x in range(2, 29)] + [(y, 29) for y in range(6, 20)],  # an L, cut at its corner
    [(5, x) for x in range(2, 30)] + [(y, 29) for y in range(6, 20)],  # an L with its corner pixel
    [(2 + k // 2, 3 + (k + 1) // 2) for k in range(40)],  # a staircase of side steps
    [(2 + k, 3 + k) for k in range(20)],  # a diagonal
    [(10, 3), (10, 4), (9, 5), (8, 5), (7, 6), (7, 7), (8, 8), (9, 8), (10, 9), (11, 10)],  # a wave
    [(3, 3), (3, 4), (3, 5), (4, 6), (5, 6), (6, 5), (6, 4), (6, 3), (5, 2), (4, 2)],  # a ring: no end
])
def test_chain_walk_visits_every_pixel_once_stepping_to_a_neighbour_from_an_end(path):
    from floortopo.graph.skeleton import _order

    pts = np.array(path)
    order = _order(pts[np.random.default_rng(0).permutation(len(pts))]).astype(int)
    assert sorted(map(tuple, order)) == sorted(path)
    assert (np.abs(np.diff(order, axis=0)).max(axis=1) == 1).all()
    ring = len(path) == 10 and path[0] == (3, 3)
    assert tuple(order[0]) == (min(path) if ring else path[0] if path[0] < path[-1] else path[-1])


def test_has_holes_finds_exactly_the_pieces_of_the_rest_that_touch_no_border():
    from skimage.measure import label

    from floortopo.raster import border_labels, has_holes

    rng = np.random.default_rng(1)
    for _ in range(200):
        mask = rng.random((12, 15)) < rng.uniform(0.4, 0.95)
        rest = label(~mask, connectivity=1)
        inside = ~border_labels(rest, rest.max() + 1)
        inside[0] = False
        assert has_holes(mask) == bool(inside.any())


def test_region_shape_without_holes_measures_what_filling_them_measures():
    from floortopo.raster import fill_small_holes, ridge_width

    rng = np.random.default_rng(2)
    for _ in range(30):
        mask = np.zeros((60, 80), bool)
        mask[10:50, 5:75] = True  # a room, sometimes L-shaped, with notches at its edge or holes
        if rng.random() < 0.4:
            mask[10:35, 5:45] = False
        for _ in range(int(rng.integers(0, 6))):
            y, x = rng.integers(0, 55), rng.integers(0, 75)
            mask[y:y + int(rng.integers(2, 8)), x:x + int(rng.integers(2, 8))] = False
        ys, xs = np.nonzero(mask)
        crop = mask[ys.min():ys.max() + 1, xs.min():xs.max() + 1]
        framed = np.pad(crop, 1)
        m = fill_small_holes(framed, int(0.25 * crop.sum()))
        assert region_shape(crop, width_quantile=0.5).width == ridge_width(np.pad(m, 1))
        assert region_shape(crop).width == ridge_width(np.pad(m, 1), 0.9)


def test_label_parts_numbers_the_kept_pieces_as_labelling_them_alone_would():
    import cv2

    from floortopo.raster import label_parts

    rng = np.random.default_rng(3)
    for _ in range(30):
        mask = rng.random((50, 60)) < rng.uniform(0.05, 0.4)
        min_area = int(rng.integers(1, 8))
        parts = label_parts(mask, min_area)
        alone = parts.labels > 0
        n, labels, stats, cents = cv2.connectedComponentsWithStats(alone.astype(np.uint8), connectivity=8)
        assert parts.count == n - 1 and np.array_equal(parts.labels, labels)
        assert np.array_equal(parts.stats[1:], stats[1:]) and np.allclose(parts.centroids[1:], cents[1:])
        assert (stats[1:, cv2.CC_STAT_AREA] >= min_area).all()
        dropped = mask & ~alone
        assert not dropped.any() or label_parts(dropped).stats[1:, cv2.CC_STAT_AREA].max() < min_area


def test_label_rooms_drops_rooms_far_smaller_than_the_median_as_a_larger_min_area_would():
    free = np.zeros((120, 200), bool)
    for x0, x1, y0, y1 in ((10, 60, 10, 60), (70, 80, 10, 20), (90, 190, 10, 110), (10, 30, 70, 90)):
        free[y0:y1, x0:x1] = True  # rooms of 2500, 100, 10000 and 400 px: median 1450
    got_labels, got = label_rooms(free, min_area=50, relative_min_area=0.3)
    want_labels, want = label_rooms(free, min_area=450)
    assert [r.area for r in want] == [2500, 10000]
    assert got == want and np.array_equal(got_labels, want_labels)


# -- graph stages on truth masks of every drawing-style family ---------------------------------------


@pytest.mark.parametrize("family", __import__("floortopo.synth.styles", fromlist=["x"]).WALL_FAMILIES)
def test_build_map_on_truth_masks_of_every_wall_family(family):
    """Fed the exact class mask, the graph stages find the rooms and doors whatever the walls look
    like: bands 4-25 px, single lines 1-3 px, outer walls of their own thickness."""
    from floortopo.evaluate import TopologyScore, score_maps
    from floortopo.synth import generate_plan

    total = TopologyScore()
    for i in range(2):
        plan = generate_plan("varied", seed=4100, index=i, family=family)
        total.add(score_maps(build_map(plan.mask).map, plan.map))
    assert total.rooms.tp >= 0.95 * total.rooms.truth, total.as_dict()
    assert total.doors.tp >= 0.95 * total.doors.truth, total.as_dict()
    assert total.rooms.fp <= 0.05 * total.rooms.truth, total.as_dict()


@pytest.mark.parametrize("wall, exterior", [(10, 5), (4, 12), (5, 26), (1, 6), (16, 6)])
def test_build_map_keeps_every_room_when_the_outer_wall_has_its_own_thickness(wall, exterior):
    """Outer walls half, twice or five times the inner ones, hairline partitions inside a thick shell: no
    plan-level collapse (a collapse to a few rooms was seen on another generator's plans)."""
    from dataclasses import replace

    from floortopo.evaluate import score_maps
    from floortopo.synth import generate_plan, plan_rng
    from floortopo.synth.styles import sample_style

    base = sample_style(plan_rng("varied", 4200, 0), family="filled" if wall > 3 else "hairline")
    look = replace(base, wall=float(wall), exterior=float(exterior), scale=1.0, skew=0.0)
    plan = generate_plan("varied", seed=4200, index=0, look=look)
    score = score_maps(build_map(plan.mask).map, plan.map)
    assert score.rooms.tp >= 0.9 * score.rooms.truth and score.rooms.fp == 0, score.as_dict()


def test_building_footprint_closes_a_wide_gap_in_a_thin_outer_wall():
    """A 6 px outer wall with 150 px of it missing: the silhouette closes at a radius of 72 px
    (gaps up to about twice the radius), not at 36. A morphological closing bridges the gap between
    two thick pieces but not between two thin line ends; the footprint grows, fills and shrinks."""
    from floortopo.graph.rooms import building_footprint, enclosing_footprint

    b = np.zeros((800, 900), bool)
    b[100:106, 100:800] = b[700:706, 100:800] = True
    b[100:706, 100:106] = b[100:706, 794:800] = True
    b[300:450, 100:106] = False
    inside = np.zeros_like(b)
    inside[110:700, 110:790] = True
    assert building_footprint(b, 36)[inside].mean() < 0.1
    assert building_footprint(b, 72)[inside].mean() > 0.97  # (shrinking back bites a little into the gap)
    assert enclosing_footprint(b, 36)[inside].mean() > 0.97  # the radius grows until the building closes
    assert not enclosing_footprint(b, 36)[:90].any()  # and the outside stays outside


def test_a_large_scan_seeks_its_footprint_radius_brought_down_and_draws_it_at_full_size():
    """The plan above drawn three times larger (2700 px, over SEARCH_SIDE): the radius is sought on
    the barrier brought down, and the silhouette of the radius it finds (twice the first, as at the
    plan's own size) is drawn at full size."""
    import cv2

    from floortopo.graph.rooms import SEARCH_SIDE, building_footprint, enclosing_footprint

    b = np.zeros((800, 900), np.uint8)
    b[100:106, 100:800] = b[700:706, 100:800] = 1
    b[100:706, 100:106] = b[100:706, 794:800] = 1
    b[300:450, 100:106] = 0
    large = cv2.resize(b, (2700, 2400), interpolation=cv2.INTER_NEAREST) > 0
    assert max(large.shape) > SEARCH_SIDE
    found = enclosing_footprint(large, 108)
    assert np.array_equal(found, building_footprint(large, 216))
    assert found[330:2100, 330:2370].mean() > 0.97 and not found[:270].any()


def test_corridors_scored_as_rooms_against_truth_without_corridors():
    """R3D and CVC-FP truth calls every enclosed space a room: a corridor found counts as that room."""
    from floortopo.evaluate import corridors_as_rooms, score_maps
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4701, index=0)
    pred = build_map(plan.mask).map
    truth = corridors_as_rooms(build_map(plan.mask).map)
    assert not truth.nodes_of("corridor") and pred.nodes_of("corridor")
    assert score_maps(pred, truth).rooms.tp < len(truth.nodes_of("room"))
    assert score_maps(corridors_as_rooms(pred), truth).rooms.tp == len(truth.nodes_of("room"))


def test_plans_drawn_side_by_side_on_one_sheet_each_get_their_own_footprint():
    """Four copies of a plan whose windows were read as background (gaps in the outer wall), two by
    two on one sheet: one convex hull round all four held the free space between them, its closing
    radius grew until the copies ran together, and six rooms of 52 were lost. Each copy closes on
    its own, as it does alone."""
    from floortopo.synth import generate_plan

    plan = generate_plan("residential", seed=9600, index=1)
    mask = np.where(plan.mask == WINDOW, 0, plan.mask).astype(np.uint8)
    h, w = mask.shape
    gap = int(0.06 * w)
    sheet = np.zeros((2 * h + gap, 2 * w + gap), np.uint8)
    for y in (0, h + gap):
        for x in (0, w + gap):
            sheet[y:y + h, x:x + w] = mask
    spaces = lambda m: len(m.nodes_of("room")) + len(m.nodes_of("corridor"))  # noqa: E731
    assert spaces(build_map(sheet).map) == 4 * spaces(build_map(mask).map)


def test_a_map_built_on_spaces_read_once_is_the_map_built_alone_and_leaves_them_as_they_were():
    from floortopo.graph.topology import read_spaces

    plan = np.kron(two_rooms(), np.ones((3, 3), np.uint8))
    plan[120:200, 350:470] = WALL
    plan[124:196, 354:466] = 0  # a box drawn closed in the right-hand room: furniture the map leaves out
    texts = [box("Office", 120, 150, 210, 180)]
    alone = build_map(plan, texts).map.to_dict()
    spaces = read_spaces(plan)
    labels, doors = spaces.labels.copy(), [(d.rooms, d.kind) for d in spaces.doors]
    assert len(spaces.regions) == 3 and len(spaces.fixtures) == 1
    unnamed = build_map(plan, (), spaces=spaces).map
    assert unnamed.to_dict() != alone and len(unnamed.nodes_of("room")) == 2  # the box is no room
    assert build_map(plan, texts, spaces=spaces).map.to_dict() == alone  # the name came, the spaces stayed
    assert (spaces.labels == labels).all() and [(d.rooms, d.kind) for d in spaces.doors] == doors
    with pytest.raises(InvalidImageError, match="read_spaces of its"):
        build_map(plan[:100], texts, spaces=spaces)  # another plan's spaces


def _plan_with_frame(frame_door: bool) -> np.ndarray:
    """Two rooms joined by a door, and beside them a small closed frame (a title cartouche), with a
    gap in its side or without."""
    c = np.zeros((420, 760), np.uint8)
    c[20:400, 20:26] = c[20:400, 394:400] = c[20:26, 20:400] = c[394:400, 20:400] = WALL
    c[20:400, 200:206] = WALL
    c[180:230, 200:206] = DOOR
    c[300:306, 560:720] = c[360:366, 560:720] = c[300:366, 560:566] = c[300:366, 714:720] = WALL
    if frame_door:
        c[300:306, 620:650] = DOOR
    return c


def test_a_closed_frame_apart_from_the_plan_is_no_room():
    rooms = lambda c, **o: len(build_map(c, options=GraphOptions(**o)).map.nodes_of("room"))  # noqa: E731
    assert rooms(_plan_with_frame(False)) == 2
    assert rooms(_plan_with_frame(False), frame_share=0) == 3
    assert rooms(_plan_with_frame(True)) == 3  # a way in: a small building of its own


def _open_hall() -> np.ndarray:
    """A hall (x 20..600) with a wall stub from its top half-way down, open below it, and an office
    right of it (x 600..760) behind a door from the hall's right half."""
    c = np.zeros((420, 780), np.uint8)
    c[20:400, 20:26] = c[20:400, 754:760] = c[20:26, 20:760] = c[394:400, 20:760] = WALL
    c[20:400, 600:606] = WALL
    c[250:300, 600:606] = DOOR
    c[20:200, 300:306] = WALL  # the stub: the two halves of the hall are open to each other below it
    return c


def test_a_space_printing_two_names_each_with_its_area_is_two_rooms_joined_by_a_passage():
    texts = [box("Ticket", 120, 100, 190, 116), box("Lobby", 124, 120, 186, 136), box("38 m²", 130, 140, 180, 154),
             box("Concourse", 400, 100, 500, 116), box("52 m²", 425, 120, 475, 134), box("Office", 650, 200, 710, 216)]
    fmap = build_map(_open_hall(), texts).map
    rooms = {n["name"]: n for n in fmap.nodes_of("room") + fmap.nodes_of("corridor")}
    assert {"Ticket Lobby", "Concourse", "Office"} <= set(rooms)
    assert len(fmap.nodes_of("room")) + len(fmap.nodes_of("corridor")) == 3
    lobby, concourse, office = (rooms[k]["id"] for k in ("Ticket Lobby", "Concourse", "Office"))
    passages = [n for n in fmap.nodes_of("opening") if n.get("type") == "passage"]
    assert [sorted(n["rooms"]) for n in passages] == [sorted([lobby, concourse])]
    assert 280 < passages[0]["x"] < 330 and passages[0]["y"] > 200  # the cut runs under the stub
    doors = fmap.nodes_of("door")
    assert [sorted(d["rooms"]) for d in doors] == [sorted([concourse, office])]
    # without areas the space parts only as a hall of 25 median spaces or more: this one is 1.6
    bare = [t for t in texts if "m²" not in t.text]
    assert len(build_map(_open_hall(), bare).map.nodes_of("room")) == 2
    assert len(build_map(_open_hall(), bare, GraphOptions(name_hall=1.5)).map.nodes_of("room")) == 3


def test_one_name_printed_twice_or_read_in_two_close_boxes_or_one_area_parts_no_space():
    twice = [box("Concourse", 120, 100, 220, 116), box("Concourse", 400, 100, 500, 116)]
    close = [box("Ticket", 120, 100, 190, 116), box("Sellers", 200, 100, 270, 116)]  # one line, two boxes
    one_area = [box("Salon", 120, 100, 190, 116), box("Séjour", 400, 100, 470, 116), box("44.38 m²", 400, 130, 470, 144)]
    for texts in (twice, close, one_area):
        fmap = build_map(_open_hall(), texts, GraphOptions(name_hall=1)).map  # a hall by its size
        assert len(fmap.nodes_of("room")) + len(fmap.nodes_of("corridor")) == 2
        assert not [n for n in fmap.nodes_of("opening") if n.get("type") == "passage"]


def test_a_door_of_a_split_space_joins_the_part_it_touches_else_the_nearest():
    from floortopo.graph.doors import DoorRegion
    from floortopo.graph.topology import _part_at

    labels = np.zeros((100, 200), np.int32)
    labels[:, :100], labels[:, 100:190] = 1, 5  # two parts of one space; x 190.. is the wall and beyond
    crop = np.ones((20, 6), bool)
    # its pixels touch part 5; its centre is put nearer part 1, so only the pixels can choose 5
    touching = DoorRegion((30.0, 50.0), 20.0, (1, 9), "door", pixels=(40, 190, crop))
    assert _part_at(labels, touching, 1, [1, 5]) == 5
    bare = DoorRegion((30.0, 50.0), 20.0, (1, 9), "door")  # no pixels (a door found across a wall)
    assert _part_at(labels, bare, 1, [1, 5]) == 1
    far = DoorRegion((199.0, 99.0), 2.0, (1, 9), "door")  # the window round it widens until it finds one
    labels[:, 100:] = 0
    assert _part_at(labels, far, 1, [1, 5]) == 1
