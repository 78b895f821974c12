import json

import networkx as nx
import numpy as np
import pytest

from floortopo.config import load_config
from floortopo.errors import ConfigError, UnknownComponentError
from floortopo.evaluate import TopologyScore, score_maps
from floortopo.mapschema import validate
from floortopo.pipeline import Pipeline
from floortopo.synth import generate_plan


@pytest.fixture(scope="module")
def plan():
    return generate_plan("hospital", seed=41)


@pytest.fixture(scope="module")
def result(plan):
    return Pipeline.from_config("no-ocr").run(plan.image)


def test_config_sources(tmp_path):
    assert load_config(None).ocr == "rapidocr"
    assert load_config("no-ocr").ocr == "none"
    assert load_config({"graph": {"min_doors": 4}}).graph.min_doors == 4
    (tmp_path / "c.toml").write_text('ocr = "none"\n[graph]\ncorner_angle = 50\n')
    cfg = load_config(tmp_path / "c.toml")
    assert cfg.ocr == "none" and cfg.graph.corner_angle == 50.0
    (tmp_path / "c.json").write_text(json.dumps({"segmenter_params": {"max_gap": 70}}))
    assert load_config(tmp_path / "c.json").segmenter_params == {"max_gap": 70}


def test_the_readmes_config_example_builds_the_default_pipeline(tmp_path):
    """The README's TOML example loads as it stands, and its auto candidates are auto's defaults."""
    from pathlib import Path

    from floortopo.segment.auto import AutoSegmenter

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    (tmp_path / "c.toml").write_text(readme.split("```toml\n", 1)[1].split("```", 1)[0])
    pipe = Pipeline.from_config(tmp_path / "c.toml")
    labels = [label for label, _ in pipe.segmenter._built()]
    assert labels == [label for label, _ in AutoSegmenter()._built()]
    assert labels == ["classical", "unet", "unet(map_max_side=1300)", "unet(map_min_side=1000)",
                      "unet(map_darken_ink=True)", "unet(map_darken_ink=True, map_bolder=True)"]


@pytest.mark.parametrize("cfg, message", [
    ({"ocrr": "none"}, "unknown key 'ocrr'; valid keys: graph, ocr, ocr_params, ocr_reread"),
    ({"graph": {"min_door": 3}}, "unknown key 'min_door'; valid keys: close_fraction"),
    ({"graph": {"min_doors": "three"}}, "'min_doors' must be int"),
    ({"segmenter": 3}, "must be a name"),
    ({"ocr_reread": "yes"}, "true or false"),
])
def test_config_errors_list_valid_keys(cfg, message):
    with pytest.raises(ConfigError, match=message):
        load_config(cfg)


def test_unknown_components():
    with pytest.raises(UnknownComponentError, match="preset"):
        load_config("fastest")
    with pytest.raises(UnknownComponentError):
        Pipeline.from_config(segmenter="cefrnn")
    with pytest.raises(ConfigError, match="no parameter"):
        Pipeline.from_config({"segmenter_params": {"gap": 3}})


def test_run_maps_a_synthetic_plan(plan, result):
    validate(json.loads(result.to_json()))
    score = score_maps(result.map, plan.map)
    assert score.rooms.tp >= 0.85 * score.rooms.truth and score.rooms.fp <= 0.1 * score.rooms.truth
    assert score.doors.tp >= 0.8 * score.doors.truth
    assert len(result.map.nodes_of("corridor")) >= 1 and result.map.nodes_of("intersection")
    kinds = {e["kind"] for e in result.map.edges}
    assert kinds == {"indoor", "branch", "trunk", "along"}
    assert result.segmentation.shape == plan.mask.shape
    assert isinstance(result.graph, nx.Graph) and result.graph.number_of_nodes() == len(result.map.nodes)
    assert {"segment", "ocr", "rooms", "intersections"} <= set(result.timings)
    back = TopologyScore.from_dict(score.as_dict())
    assert back == score and back.percentages()["rooms"] == pytest.approx(100 * score.rooms.tp / score.rooms.truth)


def test_inputs_in_every_form(plan):
    from PIL import Image

    pipe = Pipeline.from_config("no-ocr")
    a = pipe.run(plan.image).map.to_dict()
    b = pipe.run(Image.fromarray(plan.image)).map.to_dict()
    assert a == b


def test_save_formats(result, tmp_path):
    result.save(tmp_path / "m.json")
    result.save(tmp_path / "m.graphml")
    result.save(tmp_path / "m.geojson")
    validate(json.loads((tmp_path / "m.json").read_text()))
    g = nx.read_graphml(tmp_path / "m.graphml")
    assert g.number_of_nodes() == len(result.map.nodes)
    geo = json.loads((tmp_path / "m.geojson").read_text())
    assert geo["type"] == "FeatureCollection" and "pixels" in geo["properties"]["coordinates"]
    kinds = {f["geometry"]["type"] for f in geo["features"]}
    assert kinds == {"Polygon", "Point", "LineString"}
    with pytest.raises(ConfigError, match="cannot save"):
        result.save(tmp_path / "m.xml")
    assert not (tmp_path / "m.xml").exists()


def test_overlay(result, plan):
    pic = result.overlay()
    assert pic.shape == plan.image.shape and pic.dtype == np.uint8
    assert not np.array_equal(pic, plan.image)


def test_a_blueprint_is_mapped_like_the_plan_drawn_dark_on_light():
    """White strokes on dark blue paper: classical read no wall of it (0 spaces), nor unet (4 of 19)."""
    from floortopo.pipeline import Pipeline
    from floortopo.synth import generate_plan
    from test_imageio import blueprint

    plan = generate_plan("hospital", seed=9600, index=0)
    pipeline = Pipeline.from_config(segmenter="classical", ocr="none")
    spaces = lambda m: len(m.nodes_of("room")) + len(m.nodes_of("corridor"))  # noqa: E731
    drawn, printed = pipeline.run(plan.image), pipeline.run(blueprint(plan.image))
    assert spaces(printed.map) == spaces(drawn.map) == spaces(plan.map)
    assert len(printed.map.nodes_of("door")) >= len(plan.map.nodes_of("door")) - 1
    assert np.array_equal(printed.image, blueprint(plan.image))  # the result shows the plan as it came


@pytest.mark.parametrize("reread, builds", [("3.20 x 2.10m", 1), ("Linen", 2)])
def test_the_map_is_built_again_after_the_reread_only_where_it_read_a_name(monkeypatch, reread, builds):
    """Rooms left unnamed are read again enlarged; only a name (or number) read there can change
    the map, so figures alone (a room size) join the texts for the scale but cost no second build."""
    import floortopo.graph.topology as topology
    from floortopo.ocr import TextBox

    plan = generate_plan("hospital", seed=41)
    room = plan.map.nodes_of("room")[0]
    x, y = room["x"], room["y"]
    box = TextBox(reread, ((x - 20, y - 5), (x + 20, y - 5), (x + 20, y + 5), (x - 20, y + 5)), 0.9)

    class Stub:  # reads nothing on the whole plan, ``box`` when rooms are read again
        def read(self, rgb):
            return []

        def read_regions(self, rgb, boxes, **kwargs):
            return [box]

    calls = []
    real = topology.build_map
    monkeypatch.setattr(topology, "build_map", lambda *a, **k: calls.append(1) or real(*a, **k))
    pipe = Pipeline.from_config(segmenter="classical", ocr="none")
    pipe.ocr = Stub()
    result = pipe.run(plan.image)
    assert len(calls) == builds and box in result.texts
    named = [n["name"] for n in result.map.nodes_of("room") if n["name"]]
    assert named == (["Linen"] if reread == "Linen" else [])


def test_a_dimension_figure_inside_a_room_names_no_room_but_counts_for_the_scale():
    """CAD plans print dimension chains across rooms: "1800" over its line between ticks reads like a
    room number but names nothing (the map's texts keep it, for the scale); a number on clear paper
    still names its room; CJK characters OCR reads on a plan that prints Latin letters name none."""
    import cv2

    from floortopo.ocr import TextBox

    plan = generate_plan("hospital", seed=41)
    image = plan.image.copy()
    figures = []  # a chain of three 60 px spans in room:6 (unnamed, 201 x 222 px): 0.03 m a pixel
    for a, y in ((860, 330), (920, 330), (860, 380)):
        cv2.line(image, (a, y), (a + 60, y), (0, 0, 0), 1)
        for x in (a, a + 60):
            cv2.line(image, (x, y - 6), (x, y + 6), (0, 0, 0), 1)
        cv2.putText(image, "1800", (a + 12, y - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1)
        figures.append(TextBox("1800", ((a + 11, y - 15), (a + 49, y - 15), (a + 49, y - 3), (a + 11, y - 3)), 0.9))
    number = TextBox("2504", ((700, 520), (738, 520), (738, 534), (700, 534)), 0.9)  # room:13, clear paper
    hatch = TextBox("米米", ((890, 528), (916, 528), (916, 542), (890, 542)), 0.9)  # room:14: OCR's misreading
    name = TextBox("Waiting Room", ((880, 726), (968, 726), (968, 740), (880, 740)), 0.9)  # room:21

    class Stub:
        def read(self, rgb):
            return [*figures, number, hatch, name]

        def read_regions(self, rgb, boxes, **kwargs):
            return []

    pipe = Pipeline.from_config(segmenter="classical", ocr="none")
    pipe.ocr = Stub()
    result = pipe.run(image)
    names = [n["name"] for n in result.map.nodes_of("room") + result.map.nodes_of("corridor") if n["name"]]
    assert sorted(names) == ["2504", "Waiting Room"] and all(f in result.texts for f in figures)
    assert len(result.map.nodes_of("room")) == len(pipe.run(plan.image).map.nodes_of("room"))
