import numpy as np
import pytest

from floortopo.classes import DOOR, WALL, WINDOW
from floortopo.datasets import R3D, CubiCasa5K, SyntheticPlans, open_dataset
from floortopo.errors import DatasetError, UnknownComponentError


def test_r3d_split_sizes(data_dir):
    assert len(R3D(data_dir / "r3d", split="train")) == 179
    assert len(R3D(data_dir / "r3d", split="test")) == 53


def test_r3d_sample_masks_align(data_dir):
    ds = R3D(data_dir / "r3d", split="test")
    for sample in (ds[0], ds[len(ds) - 1]):
        h, w = sample.image.shape[:2]
        assert sample.mask.shape == sample.room_types.shape == sample.rooms.shape == (h, w)
        assert set(np.unique(sample.mask)) <= {0, WALL, DOOR}
        wall = sample.mask == WALL
        # walls are drawn dark in R3D plans: wall pixels are darker on average than the rest
        assert sample.image[wall].mean() < sample.image[~wall].mean() - 40
        # rooms never sit on wall or opening pixels, and there are several per plan
        assert (sample.rooms[sample.mask > 0] == 0).all()
        assert sample.rooms.max() >= 3
        assert sample.type_names[0] == "background" and sample.room_types.max() < len(sample.type_names)


def test_r3d_bad_inputs(tmp_path, data_dir):
    with pytest.raises(DatasetError, match="not found"):
        R3D(tmp_path / "nope")
    (tmp_path / "train.txt").write_text("123\n")
    (tmp_path / "train").mkdir()
    with pytest.raises(DatasetError, match="123.jpg"):
        R3D(tmp_path)
    with pytest.raises(Exception, match="split"):
        R3D(data_dir / "r3d", split="val")


def test_cubicasa_parses_svg(data_dir):
    ds = CubiCasa5K(data_dir / "cubicasa5k-samples")
    assert len(ds) == 3
    for sample in ds:
        counts = {c: int((sample.mask == c).sum()) for c in (WALL, DOOR, WINDOW)}
        assert all(v > 0 for v in counts.values()), counts
        assert sample.mask.shape == sample.image.shape[:2]
        rooms = sample.map.nodes_of("room")
        assert len(rooms) >= 5
        # walls line up with the dark pixels of the picture
        wall = sample.mask == WALL
        assert sample.image[wall].mean() < sample.image[sample.rooms > 0].mean() - 30
        assert {"kitchen", "bath"} <= {r["type"] for r in rooms}
        doors, windows = sample.map.nodes_of("door"), [o for o in sample.map.nodes_of("opening") if o["type"] == "window"]
        assert len(doors) >= 5 and len(windows) >= 3
        assert all(len(d["rooms"]) == 2 for d in doors)


def test_synthetic_loader(synth_dir):
    ds = SyntheticPlans(synth_dir)
    assert len(ds) == 12
    s = ds[0]
    assert s.mask.shape == s.image.shape[:2] and s.map is not None
    assert len(s.space_ids) == s.rooms.max()


def test_open_dataset_and_bad_kind(synth_dir):
    assert len(open_dataset(f"synth:{synth_dir}")) == 12
    with pytest.raises(UnknownComponentError, match="did you mean 'r3d'"):
        open_dataset("r3e:/x")
    with pytest.raises(DatasetError):
        open_dataset("synth:/definitely/not/here")
