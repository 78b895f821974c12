"""Regression tests on real drawings (``../shared/data/real-dev`` and CVC-FP's validation families),
with the default configuration a user gets: truth from the plans' own labels or counted by hand.
None of these plans was trained or tuned on, unless a test says so; the floors are the maps we get
today, a little below."""

from __future__ import annotations

import numpy as np
import pytest

from floortopo.evaluate import score_regions
from floortopo.imageio import load_image
from floortopo.pipeline import Pipeline


@pytest.fixture(scope="module")
def default_pipeline():
    return Pipeline.from_config("default", ocr="none")


@pytest.mark.parametrize("image, at_least, precision", [("Map_Empty.png", 11, 0.9), ("Map.png", 9, 0.8)])
def test_occupancy_map_of_a_real_office_floor(data_dir, default_pipeline, image, at_least, precision):
    """SIMP lab floor (an occupancy map, with and without furniture): rooms matched to its room
    segmentation at IoU >= 0.5, and hardly a room that is not one (with furniture, the room whose
    desks stand closest splits at the gaps between them: 10 of 12 found, 2 false, where it was 9
    and 1 before spaces were split at necks; 11 and 1 since the network reads plans under 800 px
    brought up to that size; 8 and 2 with the network trained 8000 steps more, which gained 5 points
    of rooms on R3D test, see unet's config.json; 10 and 2 since door cracks are no doors)."""
    folder = data_dir / "real-dev" / "simp-lab-floor"
    truth = load_image(folder / "roomseg.png")[:, :, 0].astype(np.int32)
    result = default_pipeline.run(load_image(folder / image))
    score = score_regions(result.rooms, truth)
    assert score.truth == 12
    assert score.matched >= at_least, score
    assert score.matched >= precision * score.predicted, score


def test_estate_agent_plan_names_its_rooms(data_dir):
    """uk-agent example5: the six room names printed on the plan (counted by hand) each name a room
    of their own, read by the default OCR."""
    result = Pipeline.from_config("default").run(data_dir / "real-dev" / "uk-agent" / "example5.jpg")
    names = {}
    for node in result.map.nodes:
        if node["kind"] in ("room", "corridor") and node.get("name"):
            names.setdefault(" ".join(node["name"].lower().split()), []).append(node["id"])
    printed = ["living room", "kitchen dining area", "sitting room", "bedroom 1", "bedroom 2", "bedroom 3"]
    found = [n for n in printed if n in names]
    assert found == printed, sorted(names)
    assert len({names[n][0] for n in printed}) == 6


@pytest.mark.parametrize("plan_id, rooms, at_least", [("IIb_CS0801", 6, 4), ("IIb_FZ0901", 8, 5)])
def test_scanned_plan_of_a_family_never_trained_on(data_dir, default_pipeline, plan_id, rooms, at_least):
    """CVC-FP plans of a family kept back (8.7 MP scans): rooms found by overlap with their
    labelled rooms, hardly any invented."""
    from floortopo.datasets import CVCFP

    plans = CVCFP(data_dir / "cvc-fp", split="val")
    sample = plans[plans.ids.index(plan_id)]
    result = default_pipeline.run(sample.image)
    score = score_regions(result.rooms, sample.rooms)
    assert score.truth == rooms
    assert score.matched >= at_least, score
    assert score.matched >= 0.75 * score.predicted, score


def test_the_margin_inside_a_plans_dimension_chains_is_not_a_space(data_dir, default_pipeline):
    """CVC-FP 10.png (a training-family plan, so a regression test, not a result): its dimension
    chains, read as walls, fence a strip round the building that the footprint closed over; that
    strip made 37 % of the mapped space, outside every labelled room and wall. The terrace and the
    carport, outside the labelled rooms too but fenced by their own lines, make the 22 % left. The
    labelled rooms are 90 % mapped (the car in the garage, drawn closed, is not)."""
    from floortopo.datasets import CVCFP
    from floortopo.graph.rooms import exterior_mask

    plans = CVCFP(data_dir / "cvc-fp", split="train", with_maps=False)
    sample = plans[plans.ids.index("10")]
    result = default_pipeline.run(sample.image)
    building = ~exterior_mask((sample.rooms == 0) & (sample.mask == 0))
    spaces = result.rooms > 0
    assert (spaces & ~building).sum() < 0.3 * spaces.sum()
    assert (spaces & (sample.rooms > 0)).sum() > 0.85 * (sample.rooms > 0).sum()


def test_a_public_building_keeps_its_halls_and_rooms_apart(data_dir, default_pipeline):
    """Cleveland Union Terminal (a scanned historic plan): six spaces named on the plan, each its own
    space in the map (points placed by hand on their names), and no space holding half of the mapped
    floor. Unet's class map alone lumps the hotel, the ticket lobby and the shop space into one space
    with 63 % of the floor, and auto kept it until its score counted lumping (the plan prompted that
    rule, so this is a regression test, not a result)."""
    names = {"Hotel Cleveland": (755, 422), "Ticket Lobby": (1311, 1111), "Baggage Room": (622, 1722),
             "Waiting Room": (1082, 1667), "Mechanical Equipment": (1867, 1655), "Shop Space": (1822, 1155)}
    result = default_pipeline.run(data_dir / "real-dev" / "wikimedia-cleveland-union-terminal" / "floor_1" / "raw.jpg")
    assert result.rooms.shape == (2144, 2784)
    spaces = {name: int(result.rooms[y, x]) for name, (x, y) in names.items()}
    assert 0 not in spaces.values() and len(set(spaces.values())) == len(names), spaces
    areas = np.bincount(result.rooms.ravel())[1:]
    assert areas.max() < 0.5 * areas.sum()


def test_a_university_floor_in_cad_hairlines_keeps_its_offices_apart(data_dir, default_pipeline):
    """CMU Gates Center, floor 5 (a CAD export in thin grey lines, 849 x 522 px): 32 offices in three rows
    round a corridor loop, a point placed by hand on each office's printed label. Today 31 come out as a
    space of their own (one of the east row runs into the corridor through its doorway), and six points
    round the loop all fall in one corridor. At real_dev.md's eighth look the north row still ran into its
    corridor (35 rooms; 45 since the tenth)."""
    south = [(105, 392), (165, 392), (240, 392), (290, 392), (340, 392), (385, 392), (430, 392), (470, 392),
             (510, 392), (550, 392)]
    east = [(728, 70), (735, 113), (741, 156), (743, 198), (749, 244), (755, 283), (758, 327), (765, 370),
            (769, 412), (773, 453)]
    north = [(60, 210), (105, 195), (150, 185), (200, 170), (255, 158), (310, 140), (355, 125), (415, 110),
             (470, 95), (520, 80), (570, 65), (620, 55)]
    loop = [(300, 190), (420, 150), (300, 345), (450, 350), (690, 250), (700, 380)]
    result = default_pipeline.run(data_dir / "real-dev" / "cmu-gates" / "gates_5_f.png")
    corridor = {int(result.rooms[y, x]) for x, y in loop}
    assert len(corridor) == 1 and 0 not in corridor
    offices = [int(result.rooms[y, x]) for x, y in south + east + north]
    own = [k for k in offices if k and k not in corridor and offices.count(k) == 1]
    assert len(own) >= 30, offices
    assert len(result.map.nodes_of("corridor")) >= 1 and len(result.map.nodes_of("room")) >= 40


def test_a_cad_export_in_light_lines_on_transparent_paper_reads_dark_on_white(data_dir):
    """MLSTRUCT-FP's office plans are cyan lines on transparent paper (a palette PNG). Put on white they
    were as light as 70 % grey (at the network's working size of the whole 65 MP sheet, a fifth of a pixel
    wide: it saw no wall); they are read as their negative, dark lines on white."""
    from PIL import Image

    from floortopo.segment import create_segmenter

    path = data_dir / "real-dev" / "mlstruct-fp" / "2cb0cff60c42d1df4f4607b2ccb7570b0464f29e.png"
    with Image.open(path) as sheet:
        corner = sheet.crop((2600, 600, 3600, 1600))  # the building's north-west corner, 1000 px a side
        corner.load()
    rgb = load_image(corner)
    lum = rgb.astype(np.float32) @ np.float32([0.299, 0.587, 0.114])
    assert np.median(lum) == 255 and 0.001 < (lum < 100).mean() < 0.05
    walls = create_segmenter("unet").segment(rgb) == 1  # the outer wall: two lines 30 px apart
    assert walls.mean() > 0.03  # 0.038; put on white, 0.026


def test_a_scan_drawn_in_light_grey_keeps_its_rooms_apart(data_dir, default_pipeline):
    """real-dev's cubi2 (a CubiCasa-style scan whose lines are light grey, 185 of 255): read as it is,
    the network finds almost no walls and the map is three spaces, the living room (OH) outside every
    one. Auto's candidate that reads it with its ink darkened (``map_darken_ink``; not the one that also
    makes it bolder: its lines are 3 px already) makes the map kept: five points placed by hand on names
    printed on the plan each fall in a space of their own (the bathroom PH's now in the corridor the
    kitchen and hall make). The plan prompted the rule: a regression test."""
    names = {"OH": (300, 130), "MH": (1190, 735), "WC": (745, 555), "VH": (740, 645), "PH": (875, 215)}
    result = default_pipeline.run(data_dir / "real-dev" / "cubicasa-style" / "cubi2.png")
    spaces = {name: int(result.rooms[y, x]) for name, (x, y) in names.items()}
    assert 0 not in spaces.values() and len(set(spaces.values())) == len(names), spaces


def test_classical_reads_the_wide_doors_of_a_300_dpi_scan_by_their_swings(data_dir):
    """CVC-FP IIa_AP3301 (a training plan, tuned on): its doors are some 81 px wide, wider than the
    80 px plain gap classical bridges, each drawn with its leaf and swing arc. Read by their arcs,
    7 of its 9 doors (its 2 Separations are passages in the truth) and 9 of its 13 rooms are found
    (2 and 2 before), hardly a door invented."""
    from floortopo.datasets import CVCFP
    from floortopo.evaluate import corridors_as_rooms, score_maps

    plans = CVCFP(data_dir / "cvc-fp", split="train")
    sample = plans[plans.ids.index("IIa_AP3301")]
    result = Pipeline.from_config(segmenter="classical", ocr="none").run(sample.image)
    score = score_maps(corridors_as_rooms(result.map), sample.map)
    assert (score.doors.truth, score.rooms.truth) == (9, 13)
    assert score.doors.tp >= 7 and score.doors.fp <= 2, score
    assert score.rooms.tp >= 8, score


def test_the_gap_between_floors_drawn_close_on_one_sheet_is_no_space(data_dir, default_pipeline):
    """R3D train plan 31318404 (a tuning plan for this rule) draws three floors some 20 px apart on a
    600 px sheet: the strip between them, which the building footprint's gap closing had made one
    space joined to all three floors through their windows, is outside, and the floors keep their
    15 spaces."""
    result = default_pipeline.run(data_dir / "r3d" / "train" / "31318404.jpg")
    assert result.rooms[146, 200] == 0  # a point in the strip between the first and the second floor
    assert len(result.map.nodes_of("room")) + len(result.map.nodes_of("corridor")) >= 14


def test_a_chinese_cad_plan_names_its_rooms_in_chinese_not_by_its_dimension_figures(data_dir):
    """FloorPlanCAD 0000-0002 (a hotel wing in CAD layer colours; auto keeps classical's map of it, so
    classical here): its two whole rooms print 备勤值班 and a dimension chain whose "2160" ran across
    them; the CJK names were dropped as debris and the figure named both rooms. Nor do they take
    "M0921", the code printed on each of the plan's three bathroom doors, as their number."""
    result = Pipeline.from_config(segmenter="classical").run(data_dir / "real-dev" / "floorplancad" / "0000-0002-1.png")
    spaces = result.map.nodes_of("room") + result.map.nodes_of("corridor")
    names = [n["name"] for n in spaces if n["name"]]
    assert names.count("备勤值班") == 2 and "2160" not in names, names
    assert not any(n.get("number") for n in spaces), [n.get("number") for n in spaces]


def test_a_label_a_tile_edge_cuts_is_read_whole_from_the_next_tile(data_dir):
    """CVC-FP Ib_CT0601 (a training plan): a crop round SEJOUR and its area, read in two tiles
    whose shared edge cuts the label. RapidOCR reads the cut fragment ("m²", "UR") surer than the
    whole text, which the duplicate check then dropped; whole boxes now win over cut ones."""
    from floortopo.datasets import CVCFP
    from floortopo.ocr import create_ocr

    plans = CVCFP(data_dir / "cvc-fp", split="train", with_maps=False)
    crop = plans[plans.ids.index("Ib_CT0601_sommaire")].image[1800:1940, 1000:1400]
    assert [b.text for b in create_ocr("rapidocr", tile=260, overlap=120).read(crop)] == ["SEJOUR", "31,48 m²"]


def test_a_door_drawn_as_a_swing_on_an_unbroken_wall_joins_its_room(data_dir, default_pipeline):
    """real-dev's cubi3 (a CubiCasa-style scan): the washroom ``sk``'s door is drawn as a quarter circle
    on the wall line, which the network reads as wall, so the washroom had no door. Auto finds the arc
    in the ink (``floortopo.segment.swing_doors``): a door within a few px of the one counted by hand,
    (347, 141), joins the washroom to the hall; and the balcony's door, marked thin by the network, is
    left as it is (marking its jambs joined the balcony to the hall). Points placed by hand; the plan
    prompted the balcony rule: a regression test."""
    result = default_pipeline.run(data_dir / "real-dev" / "cubicasa-style" / "cubi3.png")
    points = {"sk": (322, 110), "balcony": (62, 187), "hall": (206, 187)}
    spaces = {name: int(result.rooms[y, x]) for name, (x, y) in points.items()}
    assert 0 not in spaces.values() and len(set(spaces.values())) == len(points), spaces
    node_of = {int(result.rooms[int(n["y"]), int(n["x"])]): n["id"] for n in result.map.nodes
               if n["kind"] in ("room", "corridor") and result.rooms[int(n["y"]), int(n["x"])]}
    washroom, hall = node_of[spaces["sk"]], node_of[spaces["hall"]]
    assert any(abs(d["x"] - 347) < 12 and abs(d["y"] - 141) < 12 and set(d["rooms"]) == {washroom, hall}
               for d in result.map.nodes_of("door"))
