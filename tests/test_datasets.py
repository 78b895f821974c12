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
    assert len(ds) == 22  # 6 hospital, 6 residential, 10 varied (conftest)
    s = ds[0]
    assert s.mask.shape == s.image.shape[:2] and s.map is not None
    assert len(s.space_ids) == s.rooms.max()


def test_open_dataset_and_bad_kind(synth_dir):
    assert len(open_dataset(f"synth:{synth_dir}")) == 22
    with pytest.raises(UnknownComponentError, match="did you mean 'r3d'"):
        open_dataset("r3e:/x")
    with pytest.raises(DatasetError):
        open_dataset("synth:/definitely/not/here")


def test_cvcfp_doors_are_wall_gaps_between_rooms(data_dir):
    """CVC-FP doors are swing sectors; the loader makes them the gap in the wall they stand in, so
    the derived truth map has doors joining two rooms."""
    from floortopo.classes import DOOR, WALL
    from floortopo.datasets import CVCFP

    ds = CVCFP(data_dir / "cvc-fp")
    assert len(ds) == 81 and len(CVCFP(data_dir / "cvc-fp", split="val")) + len(CVCFP(data_dir / "cvc-fp", split="train")) == 81
    s = ds[ds.ids.index("10")]
    assert s.mask.shape == s.image.shape[:2]
    assert (s.mask == WALL).mean() > 0.02 and (s.mask == DOOR).any()
    rooms = s.map.nodes_of("room")
    assert len(rooms) == 12  # the plan's 12 Room polygons
    doors = s.map.nodes_of("door")
    assert len(doors) >= 6 and all(len(d["rooms"]) == 2 for d in doors)


def test_cvcfp_separations_are_passages_in_the_truth_map(data_dir):
    """CVC-FP plan 6 draws 8 doors and labels 4 ``Separation`` boundaries where no wall is drawn (a
    kitchen open to the living room): door class in the mask, but in the truth map openings of type
    "passage" between two rooms, as maps make them, so Table III's doors are the drawn ones."""
    from floortopo.classes import DOOR
    from floortopo.datasets import CVCFP
    from floortopo.datasets.cvcfp import parse_polygons, rasterise

    ds = CVCFP(data_dir / "cvc-fp")
    s = ds[ds.ids.index("6")]
    passages = [o for o in s.map.nodes_of("opening") if o.get("type") == "passage"]
    assert len(s.map.nodes_of("door")) == 8 and len(passages) == 4
    assert all(len(o["rooms"]) == 2 for o in passages)
    mask, _, where = rasterise(parse_polygons(ds._files("6")[1]), s.image.shape[:2])
    assert where.any() and (mask[where] == DOOR).all() and np.array_equal(mask, s.mask)


def test_cvcfp_door_gap_of_a_drawn_sector():
    """A wall with a 40 px gap and a quarter-circle sector hinged at one jamb: the gap, no more."""
    from floortopo.datasets.cvcfp import door_gap

    barrier = np.zeros((200, 300), bool)
    barrier[100:110, 20:120] = True
    barrier[100:110, 160:280] = True
    theta = np.linspace(0, np.pi / 2, 12)
    sector = np.vstack([[120, 110], np.c_[120 + 40 * np.cos(theta), 110 + 40 * np.sin(theta)]])
    gap = door_gap(barrier, sector, thickness=10)
    ys, xs = np.nonzero(gap)
    assert xs.min() == 120 and xs.max() == 159 and ys.min() == 100 and ys.max() == 109


def test_cvcfp_door_gap_in_a_wall_thicker_than_the_limit():
    """A garden door in a 30 px exterior wall is found in a plan of 8 px walls (depth limit 20 px):
    its jambs are wall ends as deep as the gap. A closet between two thin walls, 60 px deep, is not
    closed over: its door is a strip across its mouth."""
    from floortopo.datasets.cvcfp import door_gap

    theta = np.linspace(0, np.pi / 2, 12)
    barrier = np.zeros((240, 300), bool)
    barrier[100:130, 20:120] = True
    barrier[100:130, 160:280] = True
    sector = np.vstack([[120, 130], np.c_[120 + 40 * np.cos(theta), 130 + 40 * np.sin(theta)]])
    ys, xs = np.nonzero(door_gap(barrier, sector, thickness=8))
    assert xs.min() == 120 and xs.max() == 159 and ys.min() == 100 and ys.max() == 129

    closet = np.zeros((240, 300), bool)
    closet[40:100, 100:106] = True  # two thin walls 40 px apart, 60 px long: a closet's sides
    closet[40:100, 146:152] = True
    sector = np.vstack([[106, 100], np.c_[106 + 40 * np.cos(theta), 100 + 40 * np.sin(theta)]])
    ys, xs = np.nonzero(door_gap(closet, sector, thickness=8))
    assert xs.min() >= 106 and xs.max() <= 146 and ys.min() >= 90 and ys.max() <= 101 and len(xs) > 200


def test_cvcfp_every_door_of_a_plan_with_hairline_jambs_has_its_gap(data_dir):
    """CVC-FP IIa_SL0801: four of its 13 door sectors stand between a wall end and the side of a
    wall, where closing finds no gap; read off the sector's edge, each has one, and the truth map
    has 11 doors and a passage (8 and the passage before: rooms joined by an unlabelled gap)."""
    import cv2

    from floortopo.datasets import CVCFP
    from floortopo.datasets.cvcfp import door_gap, parse_polygons
    from floortopo.raster import ridge_width

    ds = CVCFP(data_dir / "cvc-fp", split="train")
    image, svg = ds._files("IIa_SL0801")
    polygons = parse_polygons(svg)
    barrier = np.zeros(cv2.imread(str(image)).shape[:2], np.uint8)
    for cls, pts in polygons:
        if cls in ("Wall", "Window"):
            cv2.fillPoly(barrier, [np.round(pts).astype(np.int32)], 1 if cls == "Wall" else 2)
    thickness = ridge_width(barrier == 1)
    gaps = [int(door_gap(barrier > 0, pts, thickness=thickness).sum()) for cls, pts in polygons if cls == "Door"]
    assert len(gaps) == 13 and min(gaps) > 5 * thickness ** 2, gaps
    fmap = ds[ds.ids.index("IIa_SL0801")].map  # and its one Separation a passage
    assert len(fmap.nodes_of("door")) == 11 and [o["type"] for o in fmap.nodes_of("opening")].count("passage") == 1


def test_cvcfp_rooms_grow_to_their_walls():
    from floortopo.datasets.cvcfp import grow_rooms

    rooms = np.zeros((20, 40), np.int32)
    rooms[5:15, 5:15] = 1
    rooms[5:15, 25:35] = 2
    free = np.ones_like(rooms, bool)
    free[:, 19:21] = False  # a wall between them
    grown = grow_rooms(rooms, free, reach=3)
    assert grown[10, 17] == 1 and grown[10, 22] == 2  # up to the wall on each side
    assert grown[10, 19] == 0 and grown[0, 0] == 0  # not into the wall, not beyond reach


def test_r3d_truth_map_leaves_out_openings_that_join_nothing(data_dir):
    from floortopo.datasets.truth import truth_map_from_labels
    from floortopo.mapschema import FloorMap

    # train plan 33 has openings that touch one room only (strays), which once became 'stray' nodes
    fmap = truth_map_from_labels(R3D(data_dir / "r3d", split="train")[33])
    assert {n["kind"] for n in fmap.nodes} <= {"room", "door", "opening"}
    assert all(len(d["rooms"]) == 2 for d in fmap.nodes_of("door"))
    assert FloorMap.from_dict(fmap.to_dict()).nodes == fmap.nodes  # a valid map
