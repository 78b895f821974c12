"""Invariants of the synthetic plans, checked on plans read back through the public loader."""

import hashlib

import cv2
import numpy as np
import pytest
from shapely.geometry import Point, Polygon, box

from floortopo.classes import DOOR, WINDOW
from floortopo.datasets import SyntheticPlans
from floortopo.errors import ConfigError, UnknownComponentError
from floortopo.evaluate import score_maps
from floortopo.synth import generate_plan, write_plans


@pytest.fixture(scope="module")
def samples(synth_dir):
    return list(SyntheticPlans(synth_dir))


def test_every_style_present(samples):
    styles = {s.id.split("_")[0].split("-")[0] for s in samples}
    assert styles == {"hospital", "residential", "varied"}


def test_every_room_reachable_through_doors(samples):
    import networkx as nx

    for s in samples:
        g = nx.Graph()
        spaces = [n["id"] for n in s.map.nodes if n["kind"] in ("room", "corridor")]
        g.add_nodes_from(spaces)
        for door in s.map.nodes_of("door"):
            a, b = door["rooms"]
            g.add_edge(a, b)
        entrances = [o for o in s.map.nodes_of("opening") if o["type"] == "entrance"]
        assert entrances, s.id
        start = entrances[0]["rooms"][0]
        assert nx.node_connected_component(g, start) == set(spaces), s.id


def _door_components(mask, cls):
    n, comp = cv2.connectedComponents((mask == cls).astype(np.uint8), connectivity=8)
    return n, comp


def test_each_door_lies_between_exactly_its_two_spaces(samples):
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    checked = 0
    for s in samples:
        _, comp = _door_components(s.mask, DOOR)
        for door in s.map.nodes_of("door"):
            x, y = int(round(door["x"])), int(round(door["y"]))
            window = comp[max(0, y - 3):y + 4, max(0, x - 3):x + 4]
            labels = np.unique(window[window > 0])
            assert len(labels) == 1, (s.id, door["id"], "door pixels at its centre")
            region = (comp == labels[0]).astype(np.uint8)
            ring = cv2.dilate(region, cross) > 0
            touched = {s.space_ids[k - 1] for k in np.unique(s.rooms[ring]) if k > 0}
            assert touched == set(door["rooms"]), (s.id, door["id"], touched, door["rooms"])
            checked += 1
    assert checked > 50


def test_openings_agree_with_mask(samples):
    for s in samples:
        for node in s.map.nodes_of("opening") + s.map.nodes_of("door"):
            cls = WINDOW if node.get("type") == "window" else DOOR
            x, y = int(round(node["x"])), int(round(node["y"]))
            patch = s.mask[max(0, y - 2):y + 3, max(0, x - 2):x + 3]
            assert (patch == cls).any(), (s.id, node["id"])
        # and every opening in the mask is some node's (skewed plans are resampled with nearest
        # neighbours, which can leave a stray pixel or two at a slanted edge)
        for cls, kinds in ((DOOR, ("door", "opening")), (WINDOW, ("opening",))):
            n, comp, stats, _ = cv2.connectedComponentsWithStats((s.mask == cls).astype(np.uint8), connectivity=8)
            owned = {comp[int(round(o["y"])), int(round(o["x"]))] for k in kinds for o in s.map.nodes_of(k)}
            big = {i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= 5}
            assert big <= owned, (s.id, cls, big - owned)


def test_names_drawn_inside_their_rooms(samples):
    named = 0
    for s in samples:
        for room in s.map.nodes_of("room") + s.map.nodes_of("corridor"):
            if room["name"] is None:
                assert "name_box" not in room
                continue
            poly = Polygon(room["polygon"])
            assert poly.contains(box(*room["name_box"])), (s.id, room["id"])
            assert poly.contains(Point(room["x"], room["y"]))
            named += 1
    assert named > 60


def test_truth_areas_match_masks(samples):
    for s in samples:
        counts = np.bincount(s.rooms.ravel(), minlength=len(s.space_ids) + 1)
        for label, nid in enumerate(s.space_ids, start=1):
            node = s.map.node(nid)
            assert abs(counts[label] - node["area_px"]) <= max(40, 0.03 * node["area_px"]), (s.id, nid)


def test_intersections_inside_corridors(samples):
    for s in samples:
        corridor = Polygon(s.map.nodes_of("corridor")[0]["polygon"])
        for node in s.map.nodes_of("intersection"):
            assert corridor.buffer(1).contains(Point(node["x"], node["y"])), (s.id, node["id"])
            # corridors are at least 36 px wide at the presets' scale; varied plans are drawn scaled
            scale = s.map.meta.get("style", {}).get("scale", 1.0)
            assert node["tol"] >= 36 * scale - 1
        trunk = [e for e in s.map.edges if e["kind"] == "trunk"]
        assert len(trunk) >= 1


def test_hospital_variety():
    shapes, walls, names = set(), set(), set()
    for i in range(24):
        plan = generate_plan("hospital", seed=7, index=i)
        degrees = sorted(n["degree"] for n in plan.map.nodes_of("intersection"))
        shapes.add(tuple(degrees))
        names |= {r["name"] for r in plan.map.nodes_of("room") if r["name"]}
        walls.add(int(np.percentile(cv2.distanceTransform((plan.mask == 1).astype(np.uint8), cv2.DIST_L2, 3), 99.5)))
    assert len(shapes) >= 4  # I, L, T, +, loop give different degree patterns
    assert {"Stairs", "Lift"} <= names and any(n.startswith("Ward") for n in names)
    assert len(walls) >= 3


def test_hospital_rooms_are_big_enough_to_see():
    """A corridor stopping a few pixels short of the outer wall, or a T's stem a few pixels long,
    once left a row of rooms a few pixels high (truth rooms no drawing shows). Seeds 5000 #9,
    6000 #52 and 8000 #13 had them."""
    from floortopo.synth import plan_rng
    from floortopo.synth.hospital import hospital_layout

    cases = [(5000, 9), (6000, 52), (8000, 13)] + [(11, i) for i in range(60)]
    for seed, index in cases:
        layout = hospital_layout(plan_rng("hospital", seed, index, 0))
        for space in layout.spaces:
            x0, y0, x1, y1 = space.polygon.bounds
            assert min(x1 - x0, y1 - y0) >= 30, (seed, index, space.polygon.bounds)


def test_corridors_are_as_wide_as_a_door_whatever_the_wall():
    """The varied style lays a hospital out at the presets' scale with the wall it will be drawn
    with: a thick wall drawn small once left 14-30 px between the faces of a 36-70 px corridor, so
    the corridor was a sliver no door fits (the truth mask of this plan then mapped 10 of its 17 doors)."""
    from floortopo.graph.topology import build_map
    from floortopo.synth import plan_rng
    from floortopo.synth.hospital import MIN_CLEAR, hospital_layout

    for wall in (6.0, 25.0, 60.0):
        for index in range(20):
            layout = hospital_layout(plan_rng("varied", 31, index, 0), wall=wall)
            assert min(w for _, _, w in layout.corridors.edges) - wall >= MIN_CLEAR, (wall, index)
    plan = generate_plan("varied", seed=4242, index=0, family="filled")
    found = score_maps(build_map(plan.mask).map, plan.map)
    assert found.doors.tp == found.doors.truth >= 17 and found.intersections.tp == found.intersections.truth


def test_same_seed_same_bytes(tmp_path):
    write_plans(tmp_path / "a", style="residential", n=2, seed=3)
    write_plans(tmp_path / "b", style="residential", n=2, seed=3, workers=2)
    digest = lambda d: {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(d.iterdir())}
    assert digest(tmp_path / "a") == digest(tmp_path / "b")
    write_plans(tmp_path / "c", style="residential", n=2, seed=4)
    assert digest(tmp_path / "a") != digest(tmp_path / "c")


def test_bad_arguments(tmp_path):
    with pytest.raises(UnknownComponentError, match="hospital"):
        write_plans(tmp_path, style="castle", n=1, seed=0)
    with pytest.raises(ConfigError):
        write_plans(tmp_path, style="hospital", n=0, seed=0)
    with pytest.raises(ConfigError):
        generate_plan("hospital", seed=-1)
    assert list(tmp_path.iterdir()) == []
