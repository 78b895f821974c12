"""A segmenter that runs several and keeps the one whose map holds together best.

Each candidate's class map goes through the graph stages (no OCR); the map whose largest set of
spaces joined by doors is biggest wins — a segmenter that misreads a drawing style leaves rooms
merged, leaking outside or cut off, and its map falls apart. Within ``margin`` of the best, the
earlier candidate wins. The rule was chosen on tuning plans only (``benchmarks/chooser.py``).
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from .base import Segmenter


class AutoSegmenter(Segmenter):
    """Parameters
    ----------
    candidates : tuple of str or Segmenter
        Segmenter names (or segmenters), in order of preference.
    margin : float
        A later candidate must join more than ``(1 + margin)`` times the spaces of the best earlier one.
    """

    name = "auto"
    description = "Runs unet and classical and keeps the map that holds together best."

    def __init__(self, *, candidates: tuple = ("unet", "classical"), margin: float = 0.1):
        self.candidates = candidates
        self.margin = margin
        self._segmenters = None
        self.last_choice = None  # the name the last plan was segmented by

    def _built(self) -> list:
        from . import create_segmenter

        if not isinstance(self.candidates, (list, tuple)) or not self.candidates or \
                not all((isinstance(c, str) and c != "auto") or isinstance(c, Segmenter) for c in self.candidates):
            raise ConfigError(f"The 'candidates' parameter of AutoSegmenter must be a list of segmenter names "
                              f"(not 'auto') or segmenters. Got {self.candidates!r} instead.")
        if isinstance(self.margin, bool) or not isinstance(self.margin, (int, float)) or self.margin < 0:
            raise ConfigError(f"The 'margin' parameter of AutoSegmenter must be a number >= 0. Got {self.margin!r} instead.")
        if self._segmenters is None:
            self._segmenters = [(c, create_segmenter(c)) if isinstance(c, str) else (c.name, c) for c in self.candidates]
        return self._segmenters

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        from ..graph.topology import build_map, joined_spaces

        best = None
        for name, seg in self._built():
            classes = seg.segment(rgb)
            joined = joined_spaces(build_map(classes).map)
            if best is None or joined > (1 + self.margin) * best[0]:
                best = (joined, name, classes)
        self.last_choice = best[1]
        return best[2]
