import subprocess
import sys

import numpy as np
import pytest

from floortopo.classes import to_paper_classes
from floortopo.errors import ConfigError, UnknownComponentError
from floortopo.metrics import confusion, scores
from floortopo.segment import create_segmenter, list_segmenters
from floortopo.segment.check import check_segmenter
from floortopo.synth import generate_plan


def test_registry_and_errors():
    names = [s["name"] for s in list_segmenters()]
    assert "classical" in names
    with pytest.raises(UnknownComponentError, match="did you mean 'classical'"):
        create_segmenter("clasical")
    with pytest.raises(ConfigError, match="valid: max_gap"):
        create_segmenter("classical", max_gapp=3)


def test_listing_imports_no_torch():
    code = "import sys, floortopo.segment as s; s.list_segmenters(); print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_classical_conforms():
    check_segmenter(create_segmenter("classical"))


@pytest.mark.parametrize("style, seed", [("hospital", 31), ("residential", 32)])
def test_classical_segments_synthetic_plans(style, seed):
    seg = create_segmenter("classical")
    cm = np.zeros((3, 3), np.int64)
    for i in range(2):
        plan = generate_plan(style, seed=seed, index=i)
        cm += confusion(to_paper_classes(seg.segment(plan.image)), to_paper_classes(plan.mask))
    s = scores(cm)
    assert s["iou"][1] > 0.8, s["iou"]
    assert s["iou"][2] > 0.5, s["iou"]


def test_classical_handles_skew():
    """A scanned plan a little off straight: the segmenter deskews before bridging wall gaps."""
    import cv2

    seg = create_segmenter("classical")
    plan = generate_plan("hospital", seed=33)
    h, w = plan.mask.shape
    m = cv2.getRotationMatrix2D((w / 2, h / 2), 1.2, 1.0)
    rotated = cv2.warpAffine(plan.image, m, (w, h), borderValue=(255, 255, 255))
    truth = cv2.warpAffine(plan.mask, m, (w, h), flags=cv2.INTER_NEAREST)
    straight = scores(confusion(to_paper_classes(seg.segment(plan.image)), to_paper_classes(plan.mask)))
    skewed = scores(confusion(to_paper_classes(seg.segment(rotated)), to_paper_classes(truth)))
    assert skewed["iou"][1] > 0.75 and skewed["iou"][2] > straight["iou"][2] - 0.15, (straight, skewed)



def test_plugins_register_by_entry_point(monkeypatch):
    import importlib.metadata as md

    from floortopo.segment.base import Segmenter

    class Dark(Segmenter):
        name = "dark"

        def __init__(self, *, level: int = 128):
            self.level = level

        def _segment(self, rgb):
            return (rgb.mean(axis=2) < self.level).astype(np.uint8)

    sys.modules["fake_plugin"] = type(sys)("fake_plugin")
    sys.modules["fake_plugin"].Dark = Dark
    ep = md.EntryPoint(name="dark", value="fake_plugin:Dark", group="floortopo.segmenters")
    monkeypatch.setattr(md, "entry_points", lambda group=None: [ep] if group == "floortopo.segmenters" else [])
    assert "dark" in [s["name"] for s in list_segmenters()]
    seg = create_segmenter("dark", level=100)
    check_segmenter(seg)
