"""Batch mapping, the HTML viewer (in a real headless browser) and the IMDF-style export."""

import csv
import json
import shutil
import zipfile
from pathlib import Path

import pytest

from floortopo.cli import main
from floortopo.synth import write_plans


@pytest.fixture(scope="module")
def plan_folder(tmp_path_factory):
    """Four synthetic plans in a folder tree, and one corrupt file among them."""
    gen = tmp_path_factory.mktemp("gen")
    write_plans(gen, style="hospital", n=4, seed=4400)
    src = tmp_path_factory.mktemp("plans")
    (src / "wing").mkdir()
    for i, p in enumerate(sorted(gen.glob("hospital_*[0-9].png"))):
        shutil.copy(p, (src / "wing" if i % 2 else src) / p.name)
    (src / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n not really")
    return src


def _rows(out: Path) -> dict:
    return {Path(r["plan"]).name: r for r in csv.DictReader(open(out / "summary.csv"))}


def test_batch_maps_the_good_plans_records_the_bad_one_and_resumes(plan_folder, tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert main(["batch", str(plan_folder), "-o", str(out), "--ocr", "none", "--workers", "2", "--quiet"]) == 1
    rows = _rows(out)
    assert rows["broken.png"]["status"] == "failed" and "not a readable image" in rows["broken.png"]["error"]
    mapped = [r for r in rows.values() if r["status"] == "mapped"]
    assert len(mapped) == 4 and all(int(r["rooms"]) > 5 for r in mapped)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*.json") if p.name[0] != ".") == \
        ["hospital_4400_0000.json", "hospital_4400_0002.json", "wing/hospital_4400_0001.json",
         "wing/hospital_4400_0003.json"]  # names mirror the inputs
    assert not [p for p in out.rglob("*.tmp")]  # nothing half-written
    # a second run maps nothing that is up to date: the pipeline is never asked
    import floortopo.batch as batch

    calls = []
    real = batch.map_one
    monkeypatch.setattr(batch, "map_one", lambda job, *a: calls.append(job.name) or real(job, *a))
    assert main(["batch", str(plan_folder), "-o", str(out), "--ocr", "none", "--quiet"]) == 1
    assert calls == ["broken"]  # only the failed plan is tried again
    assert [r["status"] for r in _rows(out).values()].count("skipped") == 4
    # another configuration is not up to date; --force redoes everything
    calls.clear()
    assert main(["batch", str(plan_folder / "wing"), "-o", str(out / "wing"), "--ocr", "none", "--quiet",
                 "--config", "fast"]) == 0
    assert len(calls) == 2


def test_batch_engines_give_the_same_maps(plan_folder, tmp_path):
    pytest.importorskip("dask.distributed")
    plans = [str(p) for p in sorted(plan_folder.glob("hospital_*.png"))]
    assert main(["batch", *plans, "-o", str(tmp_path / "local"), "--ocr", "none", "--quiet"]) == 0
    assert main(["batch", *plans, "-o", str(tmp_path / "dask"), "--ocr", "none", "--quiet", "--engine", "dask",
                 "--workers", "2"]) == 0
    for p in plans:
        name = Path(p).stem + ".json"
        assert (tmp_path / "local" / name).read_bytes() == (tmp_path / "dask" / name).read_bytes()


def test_batch_rejects_bad_arguments(tmp_path):
    assert main(["batch", str(tmp_path / "nothing"), "-o", str(tmp_path / "o")]) == 2
    assert main(["batch", str(tmp_path / "*.png"), "-o", str(tmp_path / "o")]) == 2
    (tmp_path / "a.png").write_bytes(b"x")
    assert main(["batch", str(tmp_path / "a.png"), "-o", str(tmp_path / "o"), "--engine", "spark"]) == 2


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def test_viewer_page_in_a_real_browser(tmp_path):
    """The page loads without a console error, has one element per node, the search highlights a
    room, picking two rooms shows a route, and its screenshot is not blank."""
    browser_path = _chromium()
    if browser_path is None:
        pytest.skip("no Chromium installed (Debian: apt-get install chromium)")
    sync_playwright = pytest.importorskip("playwright.sync_api").sync_playwright
    from floortopo.imageio import load_image
    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4401, index=0)
    (tmp_path / "map.json").write_text(plan.map.to_json())
    from floortopo.imageio import save_png

    save_png(tmp_path / "plan.png", plan.image)
    assert main(["view", str(tmp_path / "map.json"), "--image", str(tmp_path / "plan.png"),
                 "-o", str(tmp_path / "map.html")]) == 0
    page_text = (tmp_path / "map.html").read_text()
    assert "http://" not in page_text.replace("http://www.w3.org/2000/svg", "") and "https://" not in page_text
    named = [n for n in plan.map.nodes_of("room") if n["name"]]
    target = named[0]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=browser_path, args=[
            "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--no-first-run"])
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto((tmp_path / "map.html").as_uri())
        ids = page.eval_on_selector_all("svg [data-id]", "els => els.map(e => e.dataset.id)")
        assert sorted(ids) == sorted(n["id"] for n in plan.map.nodes)
        labels = page.eval_on_selector_all("svg [data-id]", "els => els.map(e => e.getAttribute('aria-label'))")
        assert all(labels) and any(target["name"] in label for label in labels)
        page.fill("#q", target["name"][:5].lower())
        hits = page.eval_on_selector_all(".space.hit", "els => els.map(e => e.dataset.id)")
        assert target["id"] in hits
        page.click(f'#rooms button[data-id="{named[0]["id"]}"]')
        page.click(f'#rooms button[data-id="{named[-1]["id"]}"]')
        steps = page.inner_text("#steps")
        assert f"You have arrived at {named[-1]['name']}." in steps
        assert page.get_attribute("#route", "points")
        page.click("#contrast")
        assert "contrast" in page.eval_on_selector("body", "b => b.className")
        page.screenshot(path=str(tmp_path / "shot.png"))
        browser.close()
    assert errors == []
    shot = load_image(tmp_path / "shot.png")
    assert shot.std() > 20  # not blank


def test_imdf_export_round_trips_through_shapely(tmp_path):
    from shapely.geometry import shape

    from floortopo.synth import generate_plan

    plan = generate_plan("hospital", seed=4402, index=0)
    plan.map.scale = None  # as a map of a plan that prints no room sizes
    (tmp_path / "map.json").write_text(plan.map.to_json())
    assert main(["export", str(tmp_path / "map.json"), "-o", str(tmp_path / "v.imdf.zip")]) == 2  # no scale
    assert not (tmp_path / "v.imdf.zip").exists()
    assert main(["export", str(tmp_path / "map.json"), "-o", str(tmp_path / "v.imdf.zip"), "--scale", "0.02"]) == 0
    with zipfile.ZipFile(tmp_path / "v.imdf.zip") as zf:
        files = {n: json.loads(zf.read(n)) for n in zf.namelist()}
    assert set(files) == {"manifest.json", "level.geojson", "unit.geojson", "opening.geojson", "amenity.geojson"}
    units = {f["id"]: shape(f["geometry"]) for f in files["unit.geojson"]["features"]}
    spaces = plan.map.nodes_of("room") + plan.map.nodes_of("corridor")
    assert len(units) == len(spaces) and all(u.is_valid and u.area > 0 for u in units.values())
    # metres: a room's area is its pixel area times the scale squared
    room = plan.map.nodes_of("room")[0]
    unit = next(f for f in files["unit.geojson"]["features"] if f["properties"]["floortopo_id"] == room["id"])
    from shapely.geometry import Polygon

    assert shape(unit["geometry"]).area == pytest.approx(Polygon(room["polygon"]).area * 0.02 ** 2, rel=1e-3)
    by_node = {f["properties"]["floortopo_id"]: f for f in files["unit.geojson"]["features"]}
    openings = files["opening.geojson"]["features"]
    assert len(openings) == len(plan.map.nodes_of("door")) + len(plan.map.nodes_of("opening"))
    for f in openings:
        line = shape(f["geometry"])
        joined = [shape(by_node[r]["geometry"]) for r in f["properties"]["joins"]]
        assert min(u.exterior.distance(line) for u in joined) < 1e-6  # on a unit's boundary
    names = {f["properties"]["name"]["en"] for f in files["amenity.geojson"]["features"]}
    assert names == {n["name"] for n in spaces if n["name"]}
    level = shape(files["level.geojson"]["features"][0]["geometry"])
    assert level.is_valid and all(level.buffer(1e-6).contains(u) for u in units.values())
    # georeferenced: WGS 84 near the origin, north up
    assert main(["export", str(tmp_path / "map.json"), "-o", str(tmp_path / "g.imdf.zip"), "--scale", "0.02",
                 "--origin=-79.9449,40.4433", "--rotation", "0"]) == 0
    with zipfile.ZipFile(tmp_path / "g.imdf.zip") as zf:
        unit = json.loads(zf.read("unit.geojson"))["features"][0]
    lon, lat = unit["geometry"]["coordinates"][0][0]
    assert abs(lon + 79.9449) < 0.01 and abs(lat - 40.4433) < 0.01 and lat < 40.4433  # y down is south
