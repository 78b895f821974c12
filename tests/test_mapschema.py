import json

import networkx as nx
import pytest

from floortopo import FloorMap, SchemaError, read_map, write_map
from floortopo.mapschema import validate


def small_map() -> FloorMap:
    m = FloorMap(200, 100)
    m.add_node({"id": "room:0", "kind": "room", "x": 40.0, "y": 50.0, "name": "Radiology",
                "polygon": [[0, 0], [80, 0], [80, 100], [0, 100]], "area_px": 7000})
    m.add_node({"id": "corridor:0", "kind": "corridor", "polygon": [[80, 0], [200, 0], [200, 100], [80, 100]]})
    m.add_node({"id": "door:0", "kind": "door", "x": 80.0, "y": 50.0, "width": 30.0, "rooms": ["room:0", "corridor:0"]})
    m.add_node({"id": "opening:0", "kind": "opening", "x": 0.0, "y": 50.0, "width": 40.0, "rooms": ["room:0"],
                "type": "window"})
    m.add_node({"id": "intersection:0", "kind": "intersection", "x": 140.0, "y": 50.0, "tol": 40.0})
    m.add_edge("room:0", "door:0", "indoor", 40.0)
    m.add_edge("door:0", "intersection:0", "branch", 60.0)
    return m


def test_round_trip_file(tmp_path):
    m = small_map()
    write_map(m, tmp_path / "m.json")
    back = read_map(tmp_path / "m.json")
    assert back.to_dict() == m.to_dict()
    assert json.loads((tmp_path / "m.json").read_text())["format"] == "floortopo.map/1"


def test_networkx_view_round_trip():
    m = small_map()
    g = m.to_networkx()
    assert g.nodes["door:0"]["rooms"] == ["room:0", "corridor:0"]
    assert g.edges["room:0", "door:0"]["kind"] == "indoor"
    assert nx.shortest_path(g, "room:0", "intersection:0") == ["room:0", "door:0", "intersection:0"]
    back = FloorMap.from_networkx(g)
    assert {n["id"] for n in back.nodes} == {n["id"] for n in m.nodes}
    assert len(back.edges) == 2


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["nodes"][0].update(kind="lounge"), "room:0.*unknown kind 'lounge'"),
    (lambda d: d["edges"].append({"source": "room:0", "target": "door:9", "kind": "indoor"}), "dangling end 'door:9'"),
    (lambda d: d["nodes"][2].update(rooms=[]), "door:0.*needs 'rooms'"),
    (lambda d: d["nodes"][2].pop("rooms"), "door:0.*needs 'rooms'"),
    (lambda d: d["nodes"][2].update(rooms=["room:0", "room:7"]), "door:0.*'room:7'"),
    (lambda d: d["nodes"][3].update(type="skylight"), "opening:0.*type"),
    (lambda d: d["edges"][0].update(kind="highway"), "unknown kind 'highway'"),
    (lambda d: d["nodes"].append(dict(d["nodes"][0])), "room:0.*twice"),
    (lambda d: d.update(format="other/2"), "expected format"),
    (lambda d: d["nodes"][4].pop("x"), "intersection:0.*'x' and 'y'"),
    (lambda d: d["nodes"][0].update(polygon=[[1, 2, 3]]), "room:0.*polygon"),
])
def test_validation_names_the_culprit(mutate, message):
    doc = json.loads(small_map().to_json())
    mutate(doc)
    with pytest.raises(SchemaError, match=message):
        validate(doc)


def test_read_map_errors(tmp_path):
    with pytest.raises(SchemaError, match="no such map file"):
        read_map(tmp_path / "absent.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(SchemaError, match="not valid JSON"):
        read_map(tmp_path / "bad.json")


def test_write_refuses_invalid_and_leaves_no_file(tmp_path):
    m = small_map()
    m.add_edge("room:0", "nowhere", "indoor")
    with pytest.raises(SchemaError):
        write_map(m, tmp_path / "m.json")
    assert list(tmp_path.iterdir()) == []
