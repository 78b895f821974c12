"""The segmenter interface: an RGB plan in, a class map of the same size out."""

from __future__ import annotations

import inspect

import numpy as np

from ..errors import ConfigError


class Segmenter:
    """Base class. Subclasses implement :meth:`_segment` on a validated (H, W, 3) uint8 RGB array.

    Constructor arguments are stored untouched (scikit-learn style), so ``get_params`` can list
    them from the signature and a benchmark can sweep them.
    """

    name = "base"
    description = ""
    weights = None  #: path of shipped weights, or None for a segmenter that needs none

    def segment(self, image) -> np.ndarray:
        """Return an (H, W) uint8 class map: 0 background, 1 wall, 2 door/opening, 3 window.

        ``image`` is a path, an ndarray or a PIL image of any common mode.
        """
        return self._checked(image, self._segment)

    def map_classes(self, image) -> np.ndarray:
        """The class map the graph stages build a map on: :meth:`segment`'s, unless the segmenter
        decides its pixels differently for maps (a network's ``map_bias``: a wall pixel missed joins
        two rooms, a door pixel missed merely costs the door's width)."""
        return self._checked(image, self._map_segment)

    def _checked(self, image, segment, *, prepared: bool = False) -> np.ndarray:
        """``segment`` on the loaded plan as dark ink on light paper (see
        :func:`~floortopo.imageio.light_paper`), turned upright first where it is drawn at an angle (see
        :mod:`~floortopo.segment.orientation`); ``prepared``: a plan another segmenter's ``_checked``
        made so already."""
        from ..imageio import light_paper, load_image
        from .orientation import segment_upright

        rgb = load_image(image)
        out = segment(rgb) if prepared else segment_upright(light_paper(rgb), segment)
        if out.shape != rgb.shape[:2] or out.dtype != np.uint8:
            raise RuntimeError(f"{self.name} returned {out.dtype} {out.shape} for a {rgb.shape[:2]} image")
        return out

    def segment_many(self, images, *, batch: int = 4) -> list[np.ndarray]:
        """Class maps for many plans (networks stack tiles of several plans into one batch)."""
        return [self.segment(image) for image in images]

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _map_segment(self, rgb: np.ndarray) -> np.ndarray:
        return self._segment(rgb)

    def share_network(self, other: "Segmenter") -> bool:
        """Run on ``other``'s loaded model where both would load the same one; whether they do (a
        segmenter without one: never)."""
        return False

    def chosen_spaces(self, classes: np.ndarray, options):
        """The :func:`~floortopo.graph.topology.read_spaces` of ``classes`` under ``options`` where this
        segmenter read them already while making that class map (auto, choosing among maps), else None."""
        return None

    def map_key(self, rgb: np.ndarray):
        """A hashable that two segmenters share only where they make the same map of ``rgb`` (so one
        map serves both), or None: none shared."""
        return None

    @classmethod
    def param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [p.name for p in sig.parameters.values() if p.name != "self" and p.kind == p.KEYWORD_ONLY]

    def get_params(self) -> dict:
        return {k: getattr(self, k) for k in self.param_names()}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({args})"


def check_positive(owner: str, **values) -> None:
    for key, value in values.items():
        if value is not None and (not isinstance(value, (int, float)) or isinstance(value, bool) or value <= 0):
            raise ConfigError(f"The {key!r} parameter of {owner} must be a positive number. Got {value!r} instead.")
