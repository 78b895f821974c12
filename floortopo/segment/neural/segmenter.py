"""Neural networks behind the segmenter interface: tiled inference at any size, torch or ONNX."""

from __future__ import annotations

import os

import numpy as np

from ...errors import ConfigError, WeightsError
from ...raster import tile_spans
from ..base import Segmenter, check_positive

RUNTIMES = ("auto", "torch", "onnx")
FLIPS = {1: [()], 2: [(), (3,)], 4: [(), (3,), (2,), (2, 3)]}  # image axes each mirrored copy flips


class NeuralSegmenter(Segmenter):
    """A trained network as a segmenter.

    Parameters
    ----------
    weights : str or Path, optional
        A folder with ``model.safetensors`` and ``config.json``; default: the weights shipped with
        floortopo for this network (an error says so when there are none).
    runtime : {"auto", "torch", "onnx"}
        ``auto`` runs onnxruntime (about twice as fast on CPU, measured in benchmarks/).
    tile, overlap : int
        Plans are cut into ``tile``-px tiles overlapping by ``overlap`` px (their probabilities are
        averaged), which also bounds the position attention's memory. ``tile`` defaults to the
        weights' own (``tile`` in config.json: larger tiles waste less on overlaps), else 512.
    flips : {1, 2, 4}, optional
        Test-time augmentation: each tile also runs mirrored left-right (2) and upside down (4), and
        the probabilities are averaged; costs that many times the time. Defaults to the weights' own
        (``flips`` in config.json, and for maps ``map_flips`` where they have one), else 1.
    map_min_side, map_max_side : int, optional
        For maps (:meth:`map_classes`), plans whose longer side is under ``map_min_side`` are brought up
        to it, and over ``map_max_side`` down to it, before the network; defaults: the weights'
        ``map_min_side`` (none: no minimum) and ``max_side``, the resolution they were trained at.
        Pixels (:meth:`segment`) are read at the plan's size within the weights' ``max_side``.
    map_darken_ink : bool
        For maps, a plan whose lines are faint (:func:`~floortopo.imageio.faint_ink`: light grey, on white
        paper or on room fills) has them darkened and its fills whitened (:func:`~floortopo.imageio.darken_ink`)
        at full size, before it is brought to the working size.
    map_bolder : bool
        With ``map_darken_ink``, a plan it darkens is also made a pixel bolder each side at the working
        size: there a CAD plan's hairlines are as thin as the network reads walls at all.
    """

    model_name = ""

    def __init__(self, *, weights=None, runtime: str = "auto", tile: int | None = None, overlap: int = 64,
                 flips: int | None = None, map_min_side: int | None = None, map_max_side: int | None = None,
                 map_darken_ink: bool = False, map_bolder: bool = False):
        self.weights = weights
        self.runtime = runtime
        self.tile = tile
        self.overlap = overlap
        self.flips = flips
        self.map_min_side = map_min_side
        self.map_max_side = map_max_side
        self.map_darken_ink = map_darken_ink
        self.map_bolder = map_bolder
        self._model = self._config = self._session = None
        self._network_of = None  # a segmenter whose loaded network and ONNX session this one runs on

    def share_network(self, other: Segmenter) -> bool:
        """Run on ``other``'s loaded network (and ONNX session, about 0.35 GB at a 4 MP plan) where both
        load the same weights the same way; whether they do."""
        same = type(other) is type(self) and (other.weights, other.runtime) == (self.weights, self.runtime)
        if same and other is not self:
            self._network_of = other._network_of or other
        return same

    def _load(self):
        if self._network_of is not None:
            return self._network_of._load()
        if self._model is None:
            from . import weights as w

            folder = self.weights or w.shipped(self.model_name)
            if folder is None:
                raise WeightsError(f"no trained weights for {self.model_name!r} ship with floortopo; train them "
                                   f"(floortopo train --model {self.model_name}) and pass weights=FOLDER")
            self._model, self._config = w.load(folder)
        return self._model, self._config

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        return self._segment_all([rgb], batch=1)[0]

    def _map_segment(self, rgb: np.ndarray) -> np.ndarray:
        return self._segment_all([rgb], batch=1, for_map=True)[0]

    def segment_many(self, images, *, batch: int = 4) -> list[np.ndarray]:
        """Class maps for many plans; tiles from all of them go through the network ``batch`` at a time
        (each read as :meth:`segment` reads it: on light paper, and a plan drawn at an angle alone,
        turned upright)."""
        from ...imageio import light_paper, load_image
        from ..orientation import plan_angle

        check_positive(type(self).__name__, batch=batch)
        rgbs = [light_paper(load_image(i)) for i in images]
        upright = [plan_angle(rgb) == 0.0 for rgb in rgbs]
        batched = iter(self._segment_all([rgb for rgb, up in zip(rgbs, upright) if up], batch=int(batch))
                       if any(upright) else [])
        return [next(batched) if up else self.segment(rgb) for rgb, up in zip(rgbs, upright)]

    def _segment_all(self, rgbs: list, batch: int, *, for_map: bool = False) -> list[np.ndarray]:
        """Class maps decided with the weights' ``class_bias``, or ``for_map`` with their ``map_bias``
        (which falls back on ``class_bias``)."""
        from ...imageio import level_paper

        self._check()
        rgbs = [level_paper(rgb) for rgb in rgbs]  # as in training
        small = [self._darkened(rgb) if for_map and self.map_darken_ink else self._working_image(rgb, for_map)
                 for rgb in rgbs]
        out = []
        for rgb, probs in zip(rgbs, self._predict_all(small, batch, flips=self._flips(for_map))):
            h, w = rgb.shape[:2]
            if probs.shape[1:] != (h, w):
                probs = _resized(probs, h, w)
            out.append(self._decide(probs, "map_bias" if for_map else "class_bias"))
        return out

    def _working_image(self, rgb: np.ndarray, for_map: bool) -> np.ndarray:
        """``rgb`` at the size the network reads it: 512 x 512 for weights trained so, else with its
        longer side within :meth:`_side_limits`."""
        import cv2

        if self._load()[1].get("input_mode") == "resize512":
            return cv2.resize(rgb, (512, 512), interpolation=cv2.INTER_AREA)
        return _working_size(rgb, *self._side_limits(for_map))

    def _side_limits(self, for_map: bool) -> tuple:
        """(min_side, max_side) a plan's longer side is brought within before the network: the
        weights' ``max_side``, and for maps this segmenter's ``map_min_side`` and ``map_max_side``,
        else the weights' ``map_min_side`` (pixels lose more than maps gain) and ``max_side``."""
        config = self._load()[1]
        if not for_map:
            return None, config.get("max_side")
        return self.map_min_side or config.get("map_min_side"), self.map_max_side or config.get("max_side")

    def map_key(self, rgb: np.ndarray):
        """Two network segmenters with equal keys make the same map of ``rgb``: the weights, how
        they run, and the size the plan is brought to."""
        _, config = self._load()
        side = (512, 512) if config.get("input_mode") == "resize512" else \
            _working_shape(rgb.shape[:2], *self._side_limits(True))
        darkens = self._darkens(rgb)
        return (type(self).__name__, str(self.weights), self.runtime, self._tile_size(), self.overlap,
                self._flips(True), side, darkens, darkens and self.map_bolder)

    def _darkened(self, rgb: np.ndarray) -> np.ndarray:
        """``rgb`` at its map's working size with faint lines darkened (at full size: a hairline brought
        down first is paler than its plan's level), and with ``map_bolder`` then a pixel bolder each side
        (faint tuning plans 5, 8 and 9 of varied seed 5000, unet's rooms darkened 5, 1 and 6 of 17, 19 and
        11; darkened and bolder 17, 17 and 11; but on real-dev's faint scan cubi2, whose lines are 3 px
        already, 31 spaces with 5 joined, against 17 with 10)."""
        import cv2

        from ...imageio import darken_ink

        dark = darken_ink(rgb)
        small = self._working_image(dark, True)
        if dark is rgb or not self.map_bolder:
            return small
        return cv2.erode(small, np.ones((3, 3), np.uint8))

    def _darkens(self, rgb: np.ndarray) -> bool:
        """Whether this segmenter's map of ``rgb`` is made from it with its faint ink darkened."""
        from ...imageio import faint_ink, level_paper

        if not self.map_darken_ink:
            return False
        return faint_ink(level_paper(rgb)) is not None

    def _check(self) -> None:
        if self.runtime not in RUNTIMES:
            raise ConfigError(f"The 'runtime' parameter of {type(self).__name__} must be one of {list(RUNTIMES)}. "
                              f"Got {self.runtime!r} instead.")
        check_positive(type(self).__name__, tile=self.tile, map_min_side=self.map_min_side,
                       map_max_side=self.map_max_side)
        for key in ("map_darken_ink", "map_bolder"):
            if not isinstance(getattr(self, key), bool):
                raise ConfigError(f"The {key!r} parameter of {type(self).__name__} must be true or false. "
                                  f"Got {getattr(self, key)!r} instead.")
        if self.flips is not None and self.flips not in FLIPS:
            raise ConfigError(f"The 'flips' parameter of {type(self).__name__} must be one of {sorted(FLIPS)}. "
                              f"Got {self.flips!r} instead.")

    def _flips(self, for_map: bool = False) -> int:
        """``flips``, else the weights' own (for maps their ``map_flips`` where given), else 1."""
        if self.flips is not None:
            return self.flips
        config = self._load()[1]
        key = "map_flips" if for_map and "map_flips" in config else "flips"
        flips = config.get(key, 1)
        if flips not in FLIPS:
            raise WeightsError(f"the weights' config.json gives {key!r} as {flips!r}; expected one of {sorted(FLIPS)}")
        return flips

    def _decide(self, probs: np.ndarray, bias_key: str = "class_bias") -> np.ndarray:
        """Class map: the most probable class after the weights' biases (none: 0): ``class_bias``,
        calibrated on pixels, or for maps ``map_bias`` where the weights have one. Overwrites ``probs``."""
        config = self._load()[1]
        bias = config.get(bias_key, config.get("class_bias"))
        if not bias:
            return _class_argmax(probs)
        logp = np.log(np.clip(probs, 1e-6, 1.0, out=probs), out=probs)  # in place: a 40 MP plan's are 0.5 GB
        logp += np.asarray(bias, np.float32)[:, None, None]
        return _class_argmax(logp)

    def _tile_size(self) -> int:
        """The tile (the weights' own unless given), capped where the exported ONNX graph has no
        pooling ahead of position attention: its deepest map must stay within the attention's token
        budget."""
        _, config = self._load()
        args = config["args"]
        tile = int(self.tile or config.get("tile", 512))
        if self.runtime == "torch" or not args.get("pam"):
            return tile
        side = int(args.get("pam_tokens", 1024) ** 0.5) * 2 ** (args.get("depth", 5) - 1)
        return min(tile, side)

    def predict_probs(self, rgb: np.ndarray) -> np.ndarray:
        """(classes, H, W) float32 class probabilities (paper levelled, before ``class_bias``),
        averaged over overlapping tiles."""
        from ...imageio import level_paper

        self._check()
        return self._predict_all([level_paper(rgb)], batch=1, flips=self._flips())[0]

    def _predict_all(self, rgbs: list, batch: int, *, flips: int) -> list[np.ndarray]:
        """Probabilities for each plan; tiles of one padded shape are stacked ``batch`` at a time."""
        t = self._tile_size()
        groups: dict[tuple, list] = {}
        for k, rgb in enumerate(rgbs):
            h, w = rgb.shape[:2]
            for y, ch in tile_spans(h, t, int(self.overlap)):
                for x, cw in tile_spans(w, t, int(self.overlap)):
                    groups.setdefault((-(-ch // 16) * 16, -(-cw // 16) * 16), []).append((k, y, x, ch, cw))
        acc = [None] * len(rgbs)
        weight = [np.zeros(rgb.shape[:2], np.float32) for rgb in rgbs]
        for (H, W), jobs in groups.items():
            for i in range(0, len(jobs), batch):
                chunk = jobs[i:i + batch]
                x = np.full((len(chunk), H, W, 3), 255, np.uint8)  # white paper around the tile
                for j, (k, y0, x0, ch, cw) in enumerate(chunk):
                    x[j, :ch, :cw] = rgbs[k][y0:y0 + ch, x0:x0 + cw]
                probs = self._probs((x.astype(np.float32) / 255.0).transpose(0, 3, 1, 2), flips)
                for j, (k, y0, x0, ch, cw) in enumerate(chunk):
                    if acc[k] is None:
                        acc[k] = np.zeros((probs.shape[1], *rgbs[k].shape[:2]), np.float32)
                    acc[k][:, y0:y0 + ch, x0:x0 + cw] += probs[j, :, :ch, :cw]
                    weight[k][y0:y0 + ch, x0:x0 + cw] += 1
        return [a / wt for a, wt in zip(acc, weight)]

    def _probs(self, batch: np.ndarray, flips: int) -> np.ndarray:
        """Class probabilities for a (N, 3, H, W) batch, averaged over the mirrored copies ``flips`` asks for
        (the networks output log-probabilities)."""
        run = self._onnx if self.runtime in ("auto", "onnx") else self._torch
        return sum(np.flip(np.exp(run(np.ascontiguousarray(np.flip(batch, axes)))), axes)
                   for axes in FLIPS[flips]) / flips

    def _torch(self, batch: np.ndarray) -> np.ndarray:
        import torch

        model, _ = self._load()
        with torch.inference_mode():
            return model(torch.from_numpy(batch)).numpy()

    def _onnx(self, batch: np.ndarray) -> np.ndarray:
        owner = self._network_of or self
        if owner._session is None:
            owner._session = onnx_session(owner._load()[0])
        return owner._session.run(None, {"image": batch})[0]


def _class_argmax(scores: np.ndarray) -> np.ndarray:
    """(H, W) uint8: the first class of highest score, as ``scores.argmax(0)``, whose int64 answer is
    8 bytes a pixel (0.5 GB for a 65 MP sheet) where this holds 5."""
    out = np.zeros(scores.shape[1:], np.uint8)
    best = scores[0].copy()
    for c in range(1, scores.shape[0]):
        wins = scores[c] > best
        out[wins] = c
        np.maximum(best, scores[c], out=best)
    return out


def _working_size(rgb: np.ndarray, min_side: int | None, max_side: int | None) -> np.ndarray:
    """``rgb`` resized to :func:`_working_shape`: brought down with area interpolation, up with cubic."""
    import cv2

    h, w = _working_shape(rgb.shape[:2], min_side, max_side)
    if (h, w) == rgb.shape[:2]:
        return rgb
    return cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA if h < rgb.shape[0] else cv2.INTER_CUBIC)


def _working_shape(shape: tuple, min_side: int | None, max_side: int | None) -> tuple:
    """(height, width) with the longer side brought within ``min_side`` and ``max_side`` (either may be
    None; config.json's ``max_side``, the working resolution the network was trained at, and for maps its
    ``map_min_side``)."""
    long = max(shape)
    f = min(1.0, max_side / long) if max_side else 1.0
    if min_side and long < min_side:
        f = min_side / long
    if f == 1.0:
        return tuple(shape)
    return max(1, round(shape[0] * f)), max(1, round(shape[1] * f))


def _resized(probs: np.ndarray, h: int, w: int) -> np.ndarray:
    """(classes, h, w) probabilities from the network's working size, one class at a time into one array."""
    import cv2

    shrink = cv2.INTER_AREA if probs.shape[1] > h else cv2.INTER_LINEAR
    out = np.empty((probs.shape[0], h, w), np.float32)
    for c, p in enumerate(probs):
        cv2.resize(p, (w, h), dst=out[c], interpolation=shrink)
    return out


def log_probs(probs: np.ndarray) -> np.ndarray:
    """Log-probabilities (floored at 1e-6) of averaged tile probabilities, where biases are added."""
    return np.log(np.clip(probs, 1e-6, 1.0))


def export_onnx(model, path_or_buffer, *, size: int | None = None) -> None:
    """Export to ONNX with dynamic batch and size (TorchScript exporter, opset 17).

    The example input is small enough that position attention runs unpooled, the branch the
    segmenter's tile cap keeps to.
    """
    import torch

    model.eval()
    size = size or 8 * 2 ** (getattr(model, "config", {}).get("depth", 5) - 1)
    example = torch.zeros(1, 3, size, size)
    axes = {"image": {0: "n", 2: "h", 3: "w"}, "logp": {0: "n", 2: "h", 3: "w"}}
    torch.onnx.export(model, example, path_or_buffer, input_names=["image"], output_names=["logp"],
                      dynamic_axes=axes, opset_version=17, dynamo=False)


def onnx_session(model):
    import io
    import warnings

    import onnxruntime as ort

    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # tracer warnings about shape-dependent branches
        export_onnx(model, buf)
    options = ort.SessionOptions()
    options.log_severity_level = 3
    threads = os.environ.get("OMP_NUM_THREADS", "")
    if threads.isdigit() and int(threads) > 0:
        # a batch worker's share of the cores (floortopo.batch): onnxruntime otherwise takes every
        # core in each worker, and the workers fight over them
        options.intra_op_num_threads = int(threads)
    return ort.InferenceSession(buf.getvalue(), options, providers=["CPUExecutionProvider"])


def _segmenter_for(model: str, doc: str):
    return type(f"{model.upper()}Segmenter", (NeuralSegmenter,), {"model_name": model, "name": model,
                                                                    "description": doc, "__doc__": doc})


CEFRNSegmenter = _segmenter_for("cefrn", "CEFRN (4.40 M parameters), trained weights.")
UNetSegmenter = _segmenter_for("unet", "Light U-Net (1.96 M parameters) trained on R3D, CVC-FP and varied "
                                       "synthetic styles.")
UNetPPSegmenter = _segmenter_for("unetpp", "UNet++ baseline.")
UNet3PSegmenter = _segmenter_for("unet3p", "UNet3+ baseline.")
DFPRSegmenter = _segmenter_for("dfpr", "DFPR-like multi-task baseline (VGG-16).")
DeepLabV3PSegmenter = _segmenter_for("deeplabv3p", "DeepLabV3+ (ResNet-101) baseline.")
