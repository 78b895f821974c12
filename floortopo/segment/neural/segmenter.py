"""Neural networks behind the segmenter interface: tiled inference at any size, torch or ONNX."""

from __future__ import annotations

import numpy as np

from ...errors import ConfigError, WeightsError
from ..base import Segmenter, check_positive

RUNTIMES = ("auto", "torch", "onnx")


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
        averaged), which also bounds the position attention's memory.
    """

    model_name = ""

    def __init__(self, *, weights=None, runtime: str = "auto", tile: int = 512, overlap: int = 64):
        self.weights = weights
        self.runtime = runtime
        self.tile = tile
        self.overlap = overlap
        self._model = self._config = self._session = None

    def _load(self):
        if self._model is None:
            from . import weights as w

            folder = self.weights or w.shipped(self.model_name)
            if folder is None:
                raise WeightsError(f"no trained weights for {self.model_name!r} ship with floortopo; train them "
                                   f"(floortopo train --model {self.model_name}) and pass weights=FOLDER")
            self._model, self._config = w.load(folder)
        return self._model, self._config

    def _segment(self, rgb: np.ndarray) -> np.ndarray:
        import cv2

        if self.runtime not in RUNTIMES:
            raise ConfigError(f"The 'runtime' parameter of {type(self).__name__} must be one of {list(RUNTIMES)}. "
                              f"Got {self.runtime!r} instead.")
        check_positive(type(self).__name__, tile=self.tile)
        _, config = self._load()
        h, w = rgb.shape[:2]
        if config.get("input_mode") == "resize512":
            small = cv2.resize(rgb, (512, 512), interpolation=cv2.INTER_AREA)
            probs = self.predict_probs(small)
            probs = np.stack([cv2.resize(p, (w, h), interpolation=cv2.INTER_LINEAR) for p in probs])
        else:
            probs = self.predict_probs(rgb)
        return probs.argmax(0).astype(np.uint8)

    def _tile_size(self) -> int:
        """The tile, capped where the exported ONNX graph has no pooling ahead of position attention:
        its deepest map must stay within the attention's token budget."""
        _, config = self._load()
        args = config["args"]
        if self.runtime == "torch" or not args.get("pam"):
            return int(self.tile)
        side = int(args.get("pam_tokens", 1024) ** 0.5) * 2 ** (args.get("depth", 5) - 1)
        return min(int(self.tile), side)

    def predict_probs(self, rgb: np.ndarray) -> np.ndarray:
        """(classes, H, W) float32 class probabilities, averaged over overlapping tiles."""
        h, w = rgb.shape[:2]
        t = self._tile_size()
        step = max(16, t - int(self.overlap))
        ys = list(range(0, max(1, h - t), step)) + [max(0, h - t)] if h > t else [0]
        xs = list(range(0, max(1, w - t), step)) + [max(0, w - t)] if w > t else [0]
        acc = None
        weight = np.zeros((h, w), np.float32)
        for y in sorted(set(ys)):
            for x in sorted(set(xs)):
                crop = rgb[y:y + t, x:x + t]
                p = self._run_tile(crop)
                if acc is None:
                    acc = np.zeros((p.shape[0], h, w), np.float32)
                acc[:, y:y + crop.shape[0], x:x + crop.shape[1]] += p
                weight[y:y + crop.shape[0], x:x + crop.shape[1]] += 1
        return acc / weight

    def _run_tile(self, crop: np.ndarray) -> np.ndarray:
        """Pad a tile to a multiple of 16 with white paper, run the network, crop the probabilities."""
        h, w = crop.shape[:2]
        H, W = -(-h // 16) * 16, -(-w // 16) * 16
        x = np.full((H, W, 3), 255, np.uint8)
        x[:h, :w] = crop
        batch = (x.astype(np.float32) / 255.0).transpose(2, 0, 1)[None]
        logp = self._onnx(batch) if self.runtime in ("auto", "onnx") else self._torch(batch)
        return np.exp(logp[0, :, :h, :w])

    def _torch(self, batch: np.ndarray) -> np.ndarray:
        import torch

        model, _ = self._load()
        with torch.inference_mode():
            return model(torch.from_numpy(batch)).numpy()

    def _onnx(self, batch: np.ndarray) -> np.ndarray:
        if self._session is None:
            self._session = onnx_session(self._load()[0])
        return self._session.run(None, {"image": batch})[0]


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
    return ort.InferenceSession(buf.getvalue(), options, providers=["CPUExecutionProvider"])


def _segmenter_for(model: str, doc: str):
    return type(f"{model.upper()}Segmenter", (NeuralSegmenter,), {"model_name": model, "name": model,
                                                                    "description": doc, "__doc__": doc})


CEFRNSegmenter = _segmenter_for("cefrn", "CEFRN (4.40 M parameters), trained weights.")
UNetPPSegmenter = _segmenter_for("unetpp", "UNet++ baseline.")
UNet3PSegmenter = _segmenter_for("unet3p", "UNet3+ baseline.")
DFPRSegmenter = _segmenter_for("dfpr", "DFPR-like multi-task baseline (VGG-16).")
DeepLabV3PSegmenter = _segmenter_for("deeplabv3p", "DeepLabV3+ (ResNet-101) baseline.")
