import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("FLOORTOPO_DATA", ROOT.parent / "shared" / "data"))


@pytest.fixture(scope="session")
def data_dir() -> Path:
    if not DATA.is_dir():
        pytest.skip(f"shared data not found at {DATA} (set FLOORTOPO_DATA)")
    return DATA


@pytest.fixture(scope="session")
def synth_dir(tmp_path_factory):
    """A few plans of each style, written once per test session through the public writer."""
    from floortopo.synth import write_plans

    out = tmp_path_factory.mktemp("synth")
    write_plans(out, style="hospital", n=6, seed=101)
    write_plans(out, style="residential", n=6, seed=202)
    write_plans(out, style="varied", n=10, seed=303)
    return out
