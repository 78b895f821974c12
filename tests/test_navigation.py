"""Routes and directions: valid shortest paths on truth maps, turns from the geometry, places by name."""

import json

import networkx as nx
import numpy as np
import pytest

from floortopo.cli import main
from floortopo.mapschema import FloorMap
from floortopo.navigation import NoRouteError, PlaceError, route
from floortopo.navigation.directions import decision_points
from floortopo.synth import generate_plan


@pytest.fixture(scope="module")
def truth_maps():
    return [generate_plan("hospital", seed=4300, index=i).map for i in range(4)] + \
        [generate_plan("residential", seed=4301, index=i).map for i in range(2)]


def _edge_graph(fmap):
    g = nx.Graph()
    for e in fmap.edges:
        g.add_edge(e["source"], e["target"], weight=e["length_px"])
    return g


def _angle(u, v):
    return np.degrees(np.arctan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]))


def test_routes_on_truth_maps_are_valid_shortest_paths_with_turns_from_their_angles(truth_maps):
    rng = np.random.default_rng(0)
    checked = 0
    for fmap in truth_maps:
        g = _edge_graph(fmap)
        pos = {n["id"]: (n["x"], n["y"]) for n in fmap.nodes}
        rooms = [n["id"] for n in fmap.nodes_of("room")]
        for _ in range(12):
            a, b = rng.choice(rooms, 2, replace=False)
            r = route(fmap, str(a), str(b))
            assert r.path[0] == a and r.path[-1] == b
            assert all(g.has_edge(p, q) for p, q in zip(r.path, r.path[1:])), r.path
            assert r.length_px == pytest.approx(nx.dijkstra_path_length(g, a, b), rel=1e-9)
            keep = decision_points(fmap, r.path)
            assert [s.at for s in r.steps] == [r.path[i] for i in keep]
            for k in range(1, len(keep) - 1):
                p, q, s = (np.array(pos[r.path[i]]) for i in (keep[k - 1], keep[k], keep[k + 1]))
                angle = _angle(q - p, s - q)
                want = "straight" if abs(angle) <= 30 else "back" if abs(angle) >= 150 else \
                    "right" if angle > 0 else "left"
                assert r.steps[k].turn == want, (r.path, k, angle)
            assert r.steps[0].turn == r.steps[-1].turn == "none"
            checked += 1
    assert checked == 72


def _corridor_map():
    """A corridor along y = 100 from x = 0 to 400; rooms north (y < 100) and south; doors on its walls.
    Walking east, north is on the left."""
    m = FloorMap(500, 300)
    m.add_node({"id": "corridor:0", "kind": "corridor", "x": 200.0, "y": 100.0, "name": None,
                "polygon": [[0, 80], [400, 80], [400, 120], [0, 120]]})
    rooms = {"room:0": ("Reception", 50, 40), "room:1": ("Pharmacy", 150, 40), "room:2": ("Store", 250, 160),
             "room:3": ("Radiology", 350, 40), "room:4": ("Stairs", 300, 40), "room:5": ("WC", 350, 160)}
    for nid, (name, x, y) in rooms.items():
        m.add_node({"id": nid, "kind": "room", "x": float(x), "y": float(y), "name": name, "number": f"1{nid[-1]}04",
                    "polygon": [[x - 40, y - 30], [x + 40, y - 30], [x + 40, y + 30], [x - 40, y + 30]]})
    m.add_node({"id": "intersection:0", "kind": "intersection", "x": 0.0, "y": 100.0, "degree": 1, "tol": 40.0})
    m.add_node({"id": "intersection:1", "kind": "intersection", "x": 400.0, "y": 100.0, "degree": 1, "tol": 40.0})
    m.add_edge("intersection:0", "intersection:1", "trunk", 400.0)
    doors = [("door:0", "room:0", 50, 80), ("door:1", "room:1", 150, 80), ("door:2", "room:2", 250, 120),
             ("door:3", "room:4", 300, 80), ("door:4", "room:3", 350, 80), ("door:5", "room:5", 350, 120)]
    for nid, room, x, y in doors:
        m.add_node({"id": nid, "kind": "door", "x": float(x), "y": float(y), "width": 30.0,
                    "rooms": [room, "corridor:0"]})
        m.add_edge(room, nid, "indoor", 40.0)
        m.add_edge(nid, "intersection:0", "branch", float(x))
        m.add_edge(nid, "intersection:1", "branch", float(400 - x))
    for (a, _, xa, _), (b, _, xb, _) in zip(doors, doors[1:]):
        m.add_edge(a, b, "along", float(abs(xb - xa)))
    return m


def test_directions_count_the_doors_on_each_side_and_name_them():
    r = route(_corridor_map(), "Reception", "radiology", m_per_px=0.05)
    text = r.text()
    # out of north-side Reception heading south, east is to the left; walking east, Pharmacy and
    # Stairs are on the left and Store on the right
    assert "turn left into the corridor" in text
    assert "passing 2 doors on your left, Pharmacy and Stairs, and 1 door on your right, Store" in text
    assert "Radiology is the third door on your left" in text
    assert r.length == {"value": round((40 + 300 + 40) * 0.05, 1), "unit": "m"}
    assert text.splitlines()[-1] == "You have arrived at Radiology."
    doc = r.to_dict()
    assert set(doc) == {"from", "to", "path", "length", "steps"}
    assert set(doc["steps"][1]) == {"at", "turn", "distance", "text"}


def test_directions_say_including_when_some_passed_doors_are_unnamed():
    m = _corridor_map()
    pharmacy = next(n for n in m.nodes if n["id"] == "room:1")
    pharmacy["name"] = pharmacy["number"] = None  # nothing to call it by
    text = route(m, "Reception", "radiology", m_per_px=0.05).text()
    assert "passing 2 doors on your left, including Stairs, and 1 door on your right, Store" in text


def test_lengths_are_pixels_without_a_scale_and_metres_with_the_maps_own():
    m = _corridor_map()
    assert route(m, "Reception", "Pharmacy").length == {"value": 180, "unit": "px"}
    m.scale = {"m_per_px": 0.02, "source": "user", "confidence": 1.0}
    assert route(m, "Reception", "Pharmacy").length == {"value": 3.6, "unit": "m"}


def test_places_by_name_number_type_and_clear_errors():
    m = _corridor_map()
    assert route(m, "  reception ", "PHARMACY").goal == "room:1"
    assert route(m, "room:0", "1104").goal == "room:1"  # a room number
    assert route(m, "Reception", "Radiolgy").goal == "room:3"  # one close spelling
    assert route(m, "Store", "nearest:wc").goal == "room:5"
    assert route(m, "Store", "nearest:stairs").goal == "room:4"
    for k, ward in ((7, "Ward 1"), (8, "Ward 2")):
        m.nodes.append(dict(m.node("room:2"), id=f"room:{k}", name=ward, number=f"17{k}"))
    with pytest.raises(PlaceError, match=r"did you mean Ward 1 \(171?7?, room:7\), Ward 2"):
        route(m, "Reception", "ward")
    with pytest.raises(PlaceError, match="no place called 'Canteen'"):
        route(m, "Reception", "Canteen")
    with pytest.raises(PlaceError, match="no place of type 'lift'"):
        route(m, "Reception", "nearest:lift")
    m.nodes.append(dict(m.node("room:5"), id="room:9", number="1904"))  # a second WC
    with pytest.raises(PlaceError, match="names 2 places"):
        route(m, "Reception", "WC")


def test_step_free_routes_avoid_stairs_and_say_when_none_exists():
    m = _corridor_map()
    # a second way from Reception to Pharmacy only through the Stairs room
    m.add_node({"id": "door:9", "kind": "door", "x": 100.0, "y": 40.0, "width": 30.0, "rooms": ["room:0", "room:4"]})
    m.add_edge("room:0", "door:9", "indoor", 5.0)
    m.add_edge("room:4", "door:9", "indoor", 5.0)
    assert "room:4" in route(m, "Reception", "Radiology").path
    assert "room:4" not in route(m, "Reception", "Radiology", step_free=True).path
    with pytest.raises(NoRouteError, match="step-free"):
        route(m, "Reception", "Stairs", step_free=True)


def test_unreachable_goals_and_maps_without_doors_are_errors():
    m = _corridor_map()
    m.add_node({"id": "room:7", "kind": "room", "x": 480.0, "y": 280.0, "name": "Vault",
                "polygon": [[460, 260], [500, 260], [500, 300], [460, 300]]})
    with pytest.raises(NoRouteError, match="no chain of doors"):
        route(m, "Reception", "Vault")
    empty = FloorMap(10, 10, nodes=[dict(m.node("room:0")), dict(m.node("room:1"))])
    with pytest.raises(NoRouteError, match="no doors"):
        route(empty, "Reception", "Pharmacy")


def test_cli_route_text_json_overlay_and_errors(tmp_path, capsys):
    from floortopo.imageio import load_image

    plan = generate_plan("hospital", seed=4302, index=0)
    (tmp_path / "map.json").write_text(plan.map.to_json())
    from floortopo.imageio import save_png

    save_png(tmp_path / "plan.png", plan.image)
    names = [n["name"] for n in plan.map.nodes_of("room")]
    rooms = [n for n in plan.map.nodes_of("room") if n["name"] and names.count(n["name"]) == 1]
    a, b = rooms[0]["name"], rooms[-1]["name"]
    assert main(["route", str(tmp_path / "map.json"), "--from", a, "--to", b]) == 0
    text = capsys.readouterr().out
    assert text.strip().splitlines()[-1] == f"You have arrived at {b}."
    assert main(["route", str(tmp_path / "map.json"), "--from", a, "--to", b, "--json", "--scale", "0.02",
                 "--overlay", str(tmp_path / "route.png"), "--image", str(tmp_path / "plan.png")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["length"]["unit"] == "m" and doc["path"][0] == rooms[0]["id"]
    assert load_image(tmp_path / "route.png").shape == plan.image.shape
    assert main(["route", str(tmp_path / "map.json"), "--from", a, "--to", "Nowhere Land"]) == 2
    assert "no place called" in capsys.readouterr().err
    assert main(["route", str(tmp_path / "map.json"), "--from", a, "--to", b, "--overlay",
                 str(tmp_path / "x.png")]) == 2  # no --image
    assert not (tmp_path / "x.png").exists()
    assert main(["route", str(tmp_path / "missing.json"), "--from", a, "--to", b]) == 2


def test_building_routes_cross_floors_by_stairs_or_lift(tmp_path):
    from floortopo.navigation.building import load_building, route_building

    m = _corridor_map()
    (tmp_path / "g.json").write_text(m.to_json())
    (tmp_path / "one.json").write_text(m.to_json())
    # stairs join the floors at their Stairs rooms, a lift at their WCs (a lift lobby, say)
    (tmp_path / "b.toml").write_text(
        '[[floors]]\nname = "G"\nmap = "g.json"\nscale = 0.05\n\n[[floors]]\nname = "1"\nmap = "one.json"\n'
        'scale = 0.05\n\n[[connections]]\nkind = "stairs"\nnodes = ["G: Stairs", "1: Stairs"]\n\n'
        '[[connections]]\nkind = "lift"\nnodes = ["G: WC", "1: WC"]\n')
    b = load_building(tmp_path / "b.toml")
    r = route_building(b, "G: Reception", "1: Radiology")
    assert r.path[0] == "G:room:0" and r.path[-1] == "1:room:3"
    assert any(s.text == "Take the stairs to floor 1." for s in r.steps)
    assert r.length["unit"] == "m"
    r = route_building(b, "G: Reception", "1: Radiology", step_free=True)
    assert any(s.text == "Take the lift to floor 1." for s in r.steps)
    assert not any(s.text.startswith("Take the stairs") for s in r.steps)
    assert not any(p.endswith("room:4") for p in r.path)  # nor through a Stairs room
    with pytest.raises(PlaceError, match="several floors"):
        route_building(b, "Reception", "1: Radiology")
    (tmp_path / "bad.toml").write_text('[[floors]]\nname = "G"\n')
    from floortopo.errors import ConfigError

    with pytest.raises(ConfigError, match="needs a name and a map"):
        load_building(tmp_path / "bad.toml")


def test_scale_read_off_printed_room_sizes_within_5_percent():
    """Room sizes as the plan prints them, at their rooms, against the room extents the graph stages
    measure on the truth mask: the scale the printing used, within 5 %."""
    from floortopo.graph.scale import parse_dimensions, scale_from_room_sizes
    from floortopo.graph.topology import build_map
    from floortopo.ocr import TextBox

    assert parse_dimensions("5.37 x 3.20M") == (5.37, 3.2)
    assert parse_dimensions("4,50m x 2,08m") == (4.5, 2.08)
    assert parse_dimensions("Bedroom") is None and parse_dimensions("12.6 m2") is None
    checked = 0
    for i in range(8):
        plan = generate_plan("varied", seed=4303, index=i)
        printed = [n for n in plan.map.nodes if n.get("dimension_text")]
        if not plan.map.scale or not printed:
            continue
        texts = [TextBox(n["dimension_text"], ((n["x"] - 5, n["y"] - 3), (n["x"] + 5, n["y"] - 3),
                                               (n["x"] + 5, n["y"] + 3), (n["x"] - 5, n["y"] + 3)), 0.9)
                 for n in printed]
        est = scale_from_room_sizes(build_map(plan.mask).map, texts)
        truth = plan.map.scale["m_per_px"]
        assert est is not None and abs(est["m_per_px"] - truth) <= 0.05 * truth, (i, est, truth)
        checked += 1
    assert checked >= 4


def test_scale_read_off_dimension_lines_within_5_percent():
    """Dimension lines with their length printed over them: a drawn chain (ticks at known pixels),
    and varied-style plans whose chains were printed at their truth scale, read by OCR."""
    import cv2

    from floortopo.graph.scale import parse_length, scale_from_dimension_lines
    from floortopo.ocr import TextBox, create_ocr

    assert [parse_length(t) for t in ("3.68", "26.34 m", "2160", "450 mm", "4,50")] == [3.68, 26.34, 2.16, 0.45, 4.5]
    assert parse_length("12") is None and parse_length("Ward 3") is None and parse_length("4.50 x 2.08m") is None
    img = np.full((120, 600, 3), 255, np.uint8)
    cv2.line(img, (50, 60), (550, 60), (0, 0, 0), 1)
    boxes = []
    for a, b, label in ((50, 250, "4.00"), (250, 550, "6.00")):  # 0.02 m a pixel
        for x in (a, b):
            cv2.line(img, (x, 54), (x, 66), (0, 0, 0), 1)
        c = (a + b) // 2
        cv2.putText(img, label, (c - 20, 52), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
        boxes.append(TextBox(label, ((c - 21, 40), (c + 21, 40), (c + 21, 53), (c - 21, 53)), 0.9))
    est = scale_from_dimension_lines(boxes, img)
    assert est["source"] == "dimension-line" and abs(est["m_per_px"] - 0.02) <= 0.001 and est["lines"] == 2
    assert scale_from_dimension_lines([TextBox("Ward 3", boxes[0].quad, 0.9)], img) is None
    ocr, checked = create_ocr("rapidocr"), 0
    for i in (0, 9, 10):  # seed 4303's plans that draw dimension chains
        plan = generate_plan("varied", seed=4303, index=i)
        est = scale_from_dimension_lines(ocr.read(plan.image), plan.image)
        truth = plan.map.scale["m_per_px"]
        assert est is not None and abs(est["m_per_px"] - truth) <= 0.05 * truth, (i, est, truth)
        checked += 1
    assert checked == 3


def test_dimension_lines_read_where_the_text_box_takes_in_its_line_and_stray_figures_disagree():
    """OCR's box round a figure often reaches over the line it sits on (CVC-FP's chains), and
    figures printed inside rooms or beside another chain give spans that agree with nothing: the
    scale comes from the figures that agree."""
    import cv2

    from floortopo.graph.scale import scale_from_dimension_lines
    from floortopo.ocr import TextBox

    img = np.full((200, 700, 3), 255, np.uint8)
    cv2.line(img, (50, 60), (650, 60), (0, 0, 0), 1)
    boxes = []
    for a, b, label in ((50, 200, "3.00"), (200, 450, "5.00"), (450, 650, "4.00")):  # 0.02 m a pixel
        for x in (a, b):
            cv2.line(img, (x, 53), (x, 67), (0, 0, 0), 1)
        c = (a + b) // 2
        cv2.putText(img, label, (c - 20, 57), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
        boxes.append(TextBox(label, ((c - 21, 44), (c + 21, 44), (c + 21, 64), (c - 21, 64)), 0.9))  # over the line
    cv2.line(img, (100, 150), (160, 150), (0, 0, 0), 1)  # a figure by a short line of something else
    cv2.line(img, (100, 144), (100, 156), (0, 0, 0), 1)
    cv2.line(img, (160, 144), (160, 156), (0, 0, 0), 1)
    cv2.putText(img, "9.50", (110, 146), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
    boxes.append(TextBox("9.50", ((109, 133), (151, 133), (151, 147), (109, 147)), 0.9))
    est = scale_from_dimension_lines(boxes, img)
    assert est["lines"] == 4 and abs(est["m_per_px"] - 0.02) <= 0.001 and est["confidence"] >= 0.5, est


def test_dimension_figures_are_the_lengths_whose_spans_agree():
    """Figures over a chain's line between its ticks agree on one scale: they are the plan's
    dimension figures. A room number over a wall line between two junctions gives a scale that
    agrees with nothing, and two figures that agree are too few to tell."""
    import cv2

    from floortopo.graph.scale import dimension_figures
    from floortopo.ocr import TextBox

    img = np.full((300, 700, 3), 255, np.uint8)

    def chain(labels, x0, step, y):
        cv2.line(img, (x0, y), (x0 + step * len(labels), y), (0, 0, 0), 1)
        boxes = []
        for k, label in enumerate(labels):
            a, b = x0 + k * step, x0 + (k + 1) * step
            for x in (a, b):
                cv2.line(img, (x, y - 6), (x, y + 6), (0, 0, 0), 1)
            c = (a + b) // 2
            cv2.putText(img, label, (c - 20, y - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
            boxes.append(TextBox(label, ((c - 21, y - 17), (c + 21, y - 17), (c + 21, y - 3), (c - 21, y - 3)), 0.9))
        return boxes

    figures = chain(["2000", "3000", "2000"], 40, 100, 60)  # 0.02 m a pixel (the middle span 100 px: 0.03)
    figures[1] = chain(["3000"], 400, 150, 60)[0]
    number = chain(["2504"], 100, 300, 200)[0]  # 300 px between the junctions: 0.0083 m a pixel
    room = TextBox("2506", ((500, 200), (540, 200), (540, 214), (500, 214)), 0.9)  # on clear paper
    assert dimension_figures([*figures, number, room], img) == figures
    assert dimension_figures([figures[0], figures[2], number, room], img) == []


def test_a_scale_that_makes_rooms_a_tenth_of_a_square_metre_is_not_plausible():
    """Centimetre figures read as millimetres agree with each other, ten times too small: read as
    centimetres where they were bare whole numbers."""
    from floortopo.graph.scale import checked_scale, plausible
    from floortopo.mapschema import FloorMap

    fmap = FloorMap(800, 600)
    for k, area in enumerate((40000, 60000, 90000)):  # px
        fmap.add_node({"id": f"room:{k}", "kind": "room", "x": 0.0, "y": 0.0, "area_px": area})
    assert plausible(fmap, 0.01)  # 6 m²
    assert not plausible(fmap, 0.001) and not plausible(fmap, 0.5)  # 0.06 m², 15 000 m²
    assert plausible(FloorMap(800, 600), 0.001)  # no spaces, nothing to judge by
    read = {"m_per_px": 0.001, "source": "dimension-line", "confidence": 1.0, "figures": "mm"}
    assert checked_scale(fmap, read)["m_per_px"] == 0.01 and checked_scale(fmap, read)["figures"] == "cm"
    assert checked_scale(fmap, {**read, "figures": None}) is None  # metre figures: no other reading
    assert checked_scale(fmap, {**read, "m_per_px": 0.01}) == {**read, "m_per_px": 0.01}
    assert checked_scale(fmap, None) is None


def test_stairs_read_off_treads_drawn_on_the_floor():
    """A flight of treads makes a room stairs with no name to say so: nearest:stairs finds it and
    a step-free route keeps out of it; evenly spaced lines, not text or dashes, count."""
    import cv2
    from shapely.geometry import Point, Polygon

    from floortopo.graph.stairs import has_treads, mark_stairs
    from floortopo.graph.topology import build_map
    from floortopo.pipeline import Pipeline

    flight = np.zeros((80, 120), bool)
    flight[10:70, 10:110:9] = True  # 12 treads, 9 px apart
    assert has_treads(flight) and has_treads(flight.T)
    assert not has_treads(flight[:, :40])  # four treads are not a flight
    text = np.zeros((80, 120), np.uint8)
    cv2.putText(text, "STAIRS", (5, 45), cv2.FONT_HERSHEY_SIMPLEX, 0.9, 1, 2)
    assert not has_treads(text > 0)
    plan = generate_plan("hospital", seed=4701, index=4)
    stairs = next(n for n in plan.map.nodes_of("room") if n.get("type") == "stairs")
    topo = build_map(plan.mask)
    found = mark_stairs(topo.map, plan.image)
    assert len(found) == 1
    node = next(n for n in topo.map.nodes if n["id"] == found[0])
    assert Polygon(node["polygon"]).contains(Point(stairs["x"], stairs["y"]))  # the truth's stairs room
    fmap = Pipeline.from_config("default", ocr="none").run(plan.image).map  # no names read
    start = next(n["id"] for n in fmap.nodes_of("room") if n.get("type") != "stairs")
    assert route(fmap, start, "nearest:stairs").path[-1] == next(
        n["id"] for n in fmap.nodes_of("room") if n.get("type") == "stairs")
    assert all(n != found[0] for n in route(fmap, start, fmap.nodes_of("room")[-1]["id"], step_free=True).path[1:-1])
