"""`floortopo map|segment|eval` end to end, and every kind of bad input: exit 0 with a valid map,
or exit 2 with one line on stderr; never a traceback, never a half-written output."""

import json
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from floortopo.cli import main
from floortopo.mapschema import read_map, validate
from floortopo.synth import generate_plan


def run(*args):
    return subprocess.run([sys.executable, "-m", "floortopo.cli", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("plan")
    plan = generate_plan("hospital", seed=41)
    Image.fromarray(plan.image).save(d / "plan.png")
    (d / "truth.json").write_text(plan.map.to_json())
    return d


def test_map_segment_eval(plan_file, tmp_path, capsys):
    out = tmp_path / "map.json"
    assert main(["map", str(plan_file / "plan.png"), "-o", str(out), "--ocr", "none",
                 "--overlay", str(tmp_path / "o.png"), "--timings"]) == 0
    validate(json.loads(out.read_text()))
    assert Image.open(tmp_path / "o.png").size == Image.open(plan_file / "plan.png").size
    assert "segment:" in capsys.readouterr().err
    assert main(["segment", str(plan_file / "plan.png"), "-o", str(tmp_path / "mask.png")]) == 0
    mask = np.asarray(Image.open(tmp_path / "mask.png"))
    assert mask.shape == np.asarray(Image.open(plan_file / "plan.png")).shape[:2] and mask.max() <= 3
    capsys.readouterr()
    assert main(["eval", str(out), str(plan_file / "truth.json"), "--json"]) == 0
    counts = json.loads(capsys.readouterr().out)
    assert counts["plans"] == 1 and counts["rooms"]["tp"] >= 0.8 * counts["rooms"]["truth"]


def test_eval_folders(plan_file, tmp_path, capsys):
    (tmp_path / "pred").mkdir()
    (tmp_path / "truth").mkdir()
    truth = (plan_file / "truth.json").read_text()
    (tmp_path / "pred" / "a.json").write_text(truth)
    (tmp_path / "truth" / "a.json").write_text(truth)
    assert main(["eval", str(tmp_path / "pred"), str(tmp_path / "truth")]) == 0
    text = capsys.readouterr().out
    assert "1 plan(s)" in text and "| rooms |" in text and "100.0" in text


def write_bad(kind, path):
    if kind == "text":
        path.write_text("not an image")
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "truncated":
        Image.fromarray(generate_plan("residential", seed=1).image).save(path)
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 3])
    elif kind == "bomb":
        Image.new("1", (12000, 11000)).save(path)
    return path


@pytest.mark.parametrize("kind, message", [
    ("text", "not a readable image"), ("empty", "not a readable image"), ("truncated", "not a readable image"),
    ("bomb", "above the limit"), ("missing", "no such image file")])
def test_bad_files_exit_2_without_output(tmp_path, kind, message):
    src = write_bad(kind, tmp_path / "in.png") if kind != "missing" else tmp_path / "absent.png"
    res = run("map", str(src), "-o", str(tmp_path / "out.json"), "--ocr", "none")
    assert res.returncode == 2, res.stderr
    assert message in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out.json").exists()


def image_of(kind):
    plan = generate_plan("hospital", seed=52).image
    return {"tiny": np.zeros((1, 1, 3), np.uint8), "white": np.full((300, 400, 3), 255, np.uint8),
            "black": np.zeros((300, 400, 3), np.uint8), "gray": plan[:, :, 0], "rgba": np.dstack([plan, np.full(plan.shape[:2], 255, np.uint8)]),
            "16bit": plan[:, :, 0].astype(np.uint16) * 257, "palette": plan, "no-rooms": _lines_only()}[kind]


def _lines_only():
    img = np.full((300, 400, 3), 255, np.uint8)
    img[100:104, 20:380] = 0
    img[20:280, 200:204] = 0
    return img


@pytest.mark.parametrize("kind", ["tiny", "white", "black", "gray", "rgba", "16bit", "palette", "no-rooms"])
def test_odd_images_give_a_valid_map_or_one_clear_error(tmp_path, kind):
    arr = image_of(kind)
    img = Image.fromarray(arr)
    if kind == "palette":
        img = img.convert("P")
    src = tmp_path / "in.png"
    img.save(src)
    out = tmp_path / "out.json"
    res = run("map", str(src), "-o", str(out), "--ocr", "none")
    assert "Traceback" not in res.stderr
    if res.returncode == 0:
        fmap = read_map(out)
        if kind in ("white", "black", "no-rooms"):
            assert fmap.nodes_of("room") == []
        if kind in ("gray", "rgba", "16bit", "palette"):
            assert len(fmap.nodes_of("room")) >= 10
    else:
        assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1
        assert not out.exists()
    if kind == "tiny":
        assert res.returncode == 2 and "at least" in res.stderr


@pytest.mark.parametrize("args, message", [
    (["--segmenter", "cefrnn"], "unknown segmenter 'cefrnn'"),
    (["--ocr", "tesseractt"], "did you mean 'tesseract'"),
    (["--config", "nope.toml"], "no such config file"),
])
def test_bad_options_exit_2(plan_file, tmp_path, args, message):
    res = run("map", str(plan_file / "plan.png"), "-o", str(tmp_path / "o.json"), *args)
    assert res.returncode == 2 and message in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "o.json").exists()


def test_bad_output_suffix_checked_before_work(plan_file, tmp_path):
    res = run("map", str(plan_file / "plan.png"), "-o", str(tmp_path / "o.txt"), "--ocr", "none")
    assert res.returncode == 2 and "must end in one of .json" in res.stderr
