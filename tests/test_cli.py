import subprocess
import sys

import pytest

from floortopo.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "floortopo.cli", *args], capture_output=True, text=True)


def test_synth_writes_plans(tmp_path):
    assert main(["synth", "--style", "residential", "--n", "2", "--seed", "1", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["residential_1_0000.json", "residential_1_0000.png", "residential_1_0000_mask.png",
                     "residential_1_0001.json", "residential_1_0001.png", "residential_1_0001_mask.png"]


@pytest.mark.parametrize("args, message", [
    (["synth", "--style", "castle", "--out", "x"], "unknown plan style 'castle'"),
    (["synth", "--style", "hospital"], "required: --out"),
    (["synth", "--style", "hospital", "--n", "zero", "--out", "x"], "invalid int value"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_usage_is_one_line_and_exit_2(tmp_path, args, message):
    res = run(*args)
    assert res.returncode == 2
    assert message in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_help_lists_commands():
    res = run("--help")
    assert res.returncode == 0 and "synth" in res.stdout
