"""A conformance check every segmenter passes (built-ins are tested with it; plug-ins can be too)."""

from __future__ import annotations

import numpy as np


def check_segmenter(segmenter) -> None:
    """Raise AssertionError unless ``segmenter`` honours the interface on awkward inputs.

    Checks: output is (H, W) uint8 in 0..3 at the input's size for odd sizes and every input form
    (gray, RGB, RGBA, bool, float, PIL); a blank page is all background; the input is not mutated;
    ``get_params`` round-trips through the constructor.
    """
    from PIL import Image

    rng = np.random.default_rng(0)
    plan = np.full((67, 93, 3), 255, np.uint8)
    plan[10:14, 5:88] = 0
    plan[50:54, 5:88] = 0
    plan[10:54, 5:9] = 0
    plan[10:54, 84:88] = 0
    inputs = [plan, plan[:, :, 0], np.dstack([plan, np.full(plan.shape[:2], 255, np.uint8)]), plan[:, :, 0] > 128,
              plan.astype(np.float32) / 255, Image.fromarray(plan).convert("P"), rng.integers(0, 255, (5, 7, 3), np.uint8)]
    for image in inputs:
        before = np.asarray(image).copy() if isinstance(image, np.ndarray) else None
        out = segmenter.segment(image)
        size = np.asarray(image).shape[:2] if isinstance(image, np.ndarray) else image.size[::-1]
        assert out.shape == tuple(size), f"output shape {out.shape} for input {size}"
        assert out.dtype == np.uint8 and out.max(initial=0) <= 3
        if before is not None:
            assert np.array_equal(before, image), "segment() changed its input"
    blank = segmenter.segment(np.full((40, 50, 3), 255, np.uint8))
    assert not blank.any(), "a blank page should be all background"
    clone = type(segmenter)(**segmenter.get_params())
    assert clone.get_params() == segmenter.get_params()
