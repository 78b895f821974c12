"""Plans drawn at an angle are segmented turned upright (floortopo.segment.orientation)."""

from __future__ import annotations

import numpy as np
import pytest

from floortopo.classes import to_paper_classes
from floortopo.graph.topology import build_map
from floortopo.metrics import confusion, scores
from floortopo.segment import create_segmenter
from floortopo.segment.orientation import plan_angle
from floortopo.synth import generate_plan


def turned(image: np.ndarray, angle: float, *, nearest: bool = False) -> np.ndarray:
    """``image`` turned ``angle`` degrees counter-clockwise on a canvas that holds all of it."""
    import cv2

    h, w = image.shape[:2]
    side = int(np.ceil(np.hypot(h, w)))
    m = cv2.getRotationMatrix2D((w / 2, h / 2), angle, 1.0)
    m[:, 2] += ((side - w) / 2, (side - h) / 2)
    white = (255, 255, 255) if image.ndim == 3 else 0
    return cv2.warpAffine(image, m, (side, side), flags=cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR,
                          borderValue=white)


@pytest.fixture(scope="module")
def plan():
    return generate_plan("residential", seed=9600, index=1)


@pytest.mark.parametrize("angle", [20.0, -35.0, 44.0])
def test_the_angle_of_a_turned_plan_is_found(plan, angle):
    assert plan_angle(turned(plan.image, angle)) == pytest.approx(-angle, abs=1.0)


@pytest.mark.parametrize("angle", [0.0, 2.0])
def test_an_upright_or_slightly_skewed_plan_is_left_as_it_is(plan, angle):
    assert plan_angle(turned(plan.image, angle)) == 0.0


def test_a_turned_plan_is_segmented_and_mapped_as_well_as_upright(plan):
    """Turned 20 degrees, classical bridged no door gap along its rows before (1 door of 13 mapped)."""
    seg = create_segmenter("classical")
    image, truth = turned(plan.image, 20.0), turned(plan.mask, 20.0, nearest=True)
    classes = seg.segment(image)
    assert classes.shape == image.shape[:2]
    s = scores(confusion(to_paper_classes(classes), to_paper_classes(truth)))
    assert s["iou"][1] > 0.75 and s["iou"][2] > 0.5, s["iou"]
    upright = build_map(seg.map_classes(plan.image)).map
    fmap = build_map(seg.map_classes(image)).map
    spaces = [len(m.nodes_of("room")) + len(m.nodes_of("corridor")) for m in (upright, fmap)]
    assert abs(spaces[1] - spaces[0]) <= 1, spaces
    assert len(fmap.nodes_of("door")) >= len(upright.nodes_of("door")) - 1


def test_a_network_turns_each_plan_of_a_batch_as_it_turns_one():
    """...and reads a negative in a batch as its positive, as ``segment`` does."""
    import cv2

    plan = generate_plan("residential", seed=9600, index=2)
    small = cv2.resize(plan.image, None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA)
    images = [small, turned(small, 25.0), 255 - small]
    seg = create_segmenter("unet")
    many = seg.segment_many(images)
    for image, classes in zip(images, many):
        assert np.array_equal(classes, seg.segment(image))


def test_the_turned_copy_of_a_real_plan_maps_like_its_upright_copy(data_dir):
    """real-dev cubicasa-style multi.jpg holds one estate-agent plan four times: turned 25 degrees
    (top left) and upright (top middle), among others. Mapped alone with the default configuration,
    the upright copy has 10 spaces and 10 doors; the turned copy had 7 and 6 before it was turned
    upright, 8 and 8 after (auto kept classical's map). Since the network reads plans under 800 px
    brought up to that size, auto keeps unet's map of the turned copy: 7 spaces, 7 doors."""
    from floortopo.imageio import load_image
    from floortopo.pipeline import Pipeline

    sheet = load_image(data_dir / "real-dev" / "cubicasa-style" / "multi.jpg")
    h, w = sheet.shape[:2]
    copies = {"turned": sheet[: h * 45 // 100, : w * 33 // 100],
              "upright": sheet[: h * 45 // 100, w * 36 // 100: w * 66 // 100]}
    pipeline = Pipeline.from_config("default", ocr="none")
    counts = {}
    for name, image in copies.items():
        fmap = pipeline.run(image).map
        counts[name] = (len(fmap.nodes_of("room")) + len(fmap.nodes_of("corridor")), len(fmap.nodes_of("door")))
    assert counts["turned"][0] >= 7 and counts["turned"][1] >= 7, counts
    assert counts["upright"][0] - counts["turned"][0] <= 3, counts


def test_a_turned_plan_on_a_sheet_of_upright_ones_is_turned_on_its_own(data_dir):
    """The whole multi.jpg sheet is upright as a whole (three of its four copies are); its turned copy
    (top left, 574 x 612 px) is segmented on its own, turned upright: 7 spaces there (3 before it
    was turned, 6 before each plan of a sheet got a footprint of its own)."""
    from floortopo.imageio import load_image
    from floortopo.pipeline import Pipeline
    from floortopo.segment.orientation import plan_parts

    sheet = load_image(data_dir / "real-dev" / "cubicasa-style" / "multi.jpg")
    assert plan_angle(sheet) == 0.0
    parts = plan_parts(sheet)
    assert len(parts) == 4
    turned = [box for mask, box in parts if plan_angle(sheet[box[1]:box[1] + box[3], box[0]:box[0] + box[2]])]
    assert len(turned) == 1 and turned[0][0] < 20 and turned[0][1] < 20
    fmap = Pipeline.from_config("default", ocr="none").run(sheet).map
    x, y, w, h = turned[0]
    inside = [n for n in fmap.nodes_of("room") + fmap.nodes_of("corridor") if x <= n["x"] < x + w and y <= n["y"] < y + h]
    assert len(inside) >= 6, len(inside)
