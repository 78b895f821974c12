"""Maps that have probably collapsed say so (``map.meta["warnings"]``), through the pipeline, the CLI,
the batch summary and the viewer; maps that hold together carry no such warning."""

import csv
import json

import numpy as np
import pytest
from PIL import Image

from floortopo.classes import DOOR, WALL
from floortopo.cli import main
from floortopo.errors import SchemaError
from floortopo.graph.plausibility import map_warnings
from floortopo.graph.topology import build_map
from floortopo.mapschema import FloorMap, validate
from floortopo.synth import generate_plan


def row_of_rooms(widths, doors):
    """Rooms side by side, ``widths`` px wide each inside 4 px walls, 120 px deep; a 24 px door in
    the wall after room i for each i in ``doors``."""
    w = sum(widths) + 4 * (len(widths) + 1) + 20
    m = np.zeros((160, w), np.uint8)
    m[20:24, 10:w - 10] = WALL
    m[140:144, 10:w - 10] = WALL
    x = 10
    for i, width in enumerate([*widths, None]):
        m[20:144, x:x + 4] = WALL
        if i - 1 in doors:
            m[70:94, x:x + 4] = DOOR
        if width is not None:
            x += 4 + width
    return m


def codes(built):
    return [w["code"] for w in map_warnings(built)]


def test_a_map_of_a_plans_own_truth_mask_carries_no_collapse_warning():
    for seed in (3, 4):
        plan = generate_plan("hospital", seed=seed)
        built = build_map(plan.mask)
        assert len(built.map.nodes_of("room")) >= 5
        assert not {"few_spaces", "lumped"} & set(codes(built))


def test_rooms_run_into_one_space_are_lumped_and_a_map_of_one_space_has_too_few():
    even = build_map(row_of_rooms([80, 80, 80, 80], doors={0, 1, 2}))
    assert codes(even) == []
    lumped = build_map(row_of_rooms([600, 40, 40], doors={0, 1}))
    assert len(lumped.map.nodes_of("room")) + len(lumped.map.nodes_of("corridor")) == 3
    warnings = map_warnings(lumped)
    assert [w["code"] for w in warnings] == ["lumped"] and "holds 8" in warnings[0]["message"]
    assert codes(build_map(row_of_rooms([300], doors=set()))) == ["few_spaces"]
    nothing = build_map(np.zeros((100, 100), np.uint8))
    assert [w["message"] for w in map_warnings(nothing)] == [
        "no room or corridor was found: the plan's walls were not read (or the image is no floor plan); try "
        "another segmenter (--segmenter)"]


def test_spaces_no_door_reaches_are_named_as_unreachable():
    built = build_map(row_of_rooms([80, 80, 80, 80], doors={0, 1}))  # no door into the fourth room
    warnings = map_warnings(built)
    assert [w["code"] for w in warnings] == ["unreachable"]
    fourth = max(built.map.nodes_of("room"), key=lambda n: n["x"])
    message = warnings[0]["message"]
    assert message.startswith("1 of 4 spaces have no door") and message.endswith(fourth["id"])
    # two buildings drawn side by side on one sheet: neither is cut off from the other
    building = row_of_rooms([80, 80, 80, 80], doors={0, 1, 2})
    sheet = np.hstack([building, np.zeros((building.shape[0], 60), np.uint8), building])
    built = build_map(sheet)
    assert len(built.map.nodes_of("room")) + len(built.map.nodes_of("corridor")) == 8 and codes(built) == []


@pytest.fixture(scope="module")
def blank_plan(tmp_path_factory):
    """A sheet with one outlined box on it: a plan's walls not read, as far as any map can tell."""
    img = np.full((300, 400, 3), 255, np.uint8)
    img[50:250, 50:53] = img[50:250, 347:350] = img[50:53, 50:350] = img[247:250, 50:350] = 0
    path = tmp_path_factory.mktemp("blank") / "blank.png"
    Image.fromarray(img).save(path)
    return path


def test_the_cli_prints_a_collapse_warning_and_the_map_and_page_carry_it(blank_plan, tmp_path, capsys):
    out = tmp_path / "map.json"
    assert main(["map", str(blank_plan), "-o", str(out), "--ocr", "none"]) == 0
    assert "floortopo: warning: only 1 space was found" in capsys.readouterr().err
    doc = json.loads(out.read_text())
    validate(doc)
    assert [w["code"] for w in doc["meta"]["warnings"]] == ["few_spaces"]
    assert main(["view", str(out), "--image", str(blank_plan), "-o", str(tmp_path / "map.html")]) == 0
    page = (tmp_path / "map.html").read_text()
    assert '<div role="alert">' in page and "only 1 space was found" in page


def test_a_good_map_has_no_alert_and_the_batch_summary_lists_warnings(blank_plan, tmp_path):
    plan = generate_plan("hospital", seed=41)
    folder = tmp_path / "plans"
    folder.mkdir()
    Image.fromarray(plan.image).save(folder / "good.png")
    (folder / "blank.png").write_bytes(blank_plan.read_bytes())
    assert main(["batch", str(folder), "-o", str(tmp_path / "out"), "--ocr", "none", "--quiet"]) == 0
    rows = {r["plan"].rsplit("/", 1)[-1]: r for r in csv.DictReader(open(tmp_path / "out" / "summary.csv"))}
    assert rows["blank.png"]["warnings"] == "few_spaces" and rows["good.png"]["warnings"] == ""
    assert main(["view", str(tmp_path / "out" / "good.json"), "--image", str(folder / "good.png"),
                 "-o", str(tmp_path / "good.html")]) == 0
    assert 'role="alert"' not in (tmp_path / "good.html").read_text()


@pytest.mark.parametrize("warnings", [["walls missed"], [{"code": "lumped"}], {"code": "x", "message": "y"}])
def test_malformed_warnings_are_a_schema_error(warnings):
    doc = json.loads(FloorMap(10, 10).to_json())
    doc["meta"] = {"warnings": warnings}
    with pytest.raises(SchemaError, match="meta.warnings"):
        validate(doc)


def test_a_route_or_export_of_a_collapsed_map_comes_with_the_maps_warning(tmp_path, capsys):
    built = build_map(row_of_rooms([600, 40, 40], doors={0, 1}))
    built.map.meta["warnings"] = map_warnings(built)
    (tmp_path / "map.json").write_text(built.map.to_json())
    rooms = sorted(built.map.nodes_of("room") + built.map.nodes_of("corridor"), key=lambda n: n["x"])
    assert main(["route", str(tmp_path / "map.json"), "--from", rooms[0]["id"], "--to", rooms[-1]["id"]]) == 0
    out = capsys.readouterr()
    assert "You have arrived" in out.out
    assert "floortopo: warning: this map may be wrong: one space holds 8" in out.err
    assert main(["export", str(tmp_path / "map.json"), "-o", str(tmp_path / "map.geojson")]) == 0
    assert "this map may be wrong: one space holds 8" in capsys.readouterr().err
    even = build_map(row_of_rooms([80, 80, 80], doors={0, 1}))
    even.map.meta["warnings"] = map_warnings(even)
    (tmp_path / "even.json").write_text(even.map.to_json())
    rooms = sorted(even.map.nodes_of("room") + even.map.nodes_of("corridor"), key=lambda n: n["x"])
    assert main(["route", str(tmp_path / "even.json"), "--from", rooms[0]["id"], "--to", rooms[-1]["id"]]) == 0
    assert "warning" not in capsys.readouterr().err


def test_the_overlay_of_a_collapsed_map_has_a_red_band_and_the_result_lists_its_warnings(blank_plan):
    from floortopo.pipeline import Pipeline

    pipe = Pipeline.from_config({"segmenter": "auto", "ocr": "none"})
    blank = pipe.run(blank_plan)
    assert [w["code"] for w in blank.warnings] == ["few_spaces"]
    picture = blank.overlay()
    assert picture.shape == blank.image.shape and tuple(picture[1, -2]) == (200, 30, 30)
    good = pipe.run(generate_plan("hospital", seed=41).image)
    assert good.warnings == [] and tuple(good.overlay()[1, -2]) != (200, 30, 30)
