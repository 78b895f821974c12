"""Reading plans in any common form, and writing outputs atomically (never half-written)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from .errors import InvalidImageError

#: refuse images above this many pixels (decompression bombs); 16 MP plans are well inside
MAX_PIXELS = 120_000_000


def load_image(source, *, max_pixels: int = MAX_PIXELS) -> np.ndarray:
    """Return a plan as an (H, W, 3) uint8 RGB array.

    Parameters
    ----------
    source : str, Path, ndarray or PIL.Image.Image
        A file path; an (H, W) or (H, W, 1|3|4) array of uint8, uint16, bool or float in [0, 1]
        (arrays are taken as RGB, not BGR); or a PIL image of any mode.

    Raises
    ------
    InvalidImageError
        When the file is missing, not an image, truncated, too large, or the array has a bad shape.

    Examples
    --------
    >>> load_image(np.zeros((4, 5), np.uint8)).shape
    (4, 5, 3)
    """
    from PIL import Image

    if isinstance(source, (str, os.PathLike)):
        return _load_file(Path(source), max_pixels)
    if isinstance(source, Image.Image):
        return _from_pil(source, "PIL image", max_pixels)
    if isinstance(source, np.ndarray):
        return _from_array(source)
    raise InvalidImageError(f"expected an image path, ndarray or PIL image, got {type(source).__name__}")


def _load_file(path: Path, max_pixels: int) -> np.ndarray:
    from PIL import Image

    if not path.is_file():
        raise InvalidImageError(f"{path}: no such image file")
    Image.MAX_IMAGE_PIXELS = None  # we apply our own limit below, before decoding
    try:
        with Image.open(path) as img:
            return _from_pil(img, str(path), max_pixels)
    except InvalidImageError:
        raise
    except (OSError, SyntaxError, ValueError) as exc:  # PIL's errors for unreadable/truncated files
        raise InvalidImageError(f"{path}: not a readable image ({exc})") from None


def _from_pil(img, what: str, max_pixels: int) -> np.ndarray:
    w, h = img.size
    if w * h > max_pixels:
        raise InvalidImageError(f"{what}: {w}x{h} px is above the limit of {max_pixels} pixels")
    if w == 0 or h == 0:
        raise InvalidImageError(f"{what}: empty image ({w}x{h})")
    img.load()
    if img.mode in ("I;16", "I;16B", "I;16L", "I"):
        arr = np.asarray(img).astype(np.float64)
        peak = 65535.0 if arr.max(initial=0) > 255 else 255.0
        return _gray_to_rgb((arr / peak * 255).round().astype(np.uint8))
    if img.mode in ("RGBA", "LA", "P", "PA"):
        img = img.convert("RGBA")
        arr = np.asarray(img)
        return _composite(arr)
    return np.ascontiguousarray(np.asarray(img.convert("RGB")))


def _from_array(arr: np.ndarray) -> np.ndarray:
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[2] not in (3, 4)):
        raise InvalidImageError(f"expected an (H, W), (H, W, 3) or (H, W, 4) array, got shape {arr.shape}")
    if arr.shape[0] == 0 or arr.shape[1] == 0:
        raise InvalidImageError(f"empty image array of shape {arr.shape}")
    arr = _to_uint8(arr)
    if arr.ndim == 2:
        return _gray_to_rgb(arr)
    if arr.shape[2] == 4:
        return _composite(arr)
    return np.ascontiguousarray(arr)


def _to_uint8(arr: np.ndarray) -> np.ndarray:
    if arr.dtype == np.uint8:
        return arr
    if arr.dtype == bool:
        return arr.astype(np.uint8) * 255
    if arr.dtype == np.uint16:
        return (arr.astype(np.float64) / 65535 * 255).round().astype(np.uint8)
    if np.issubdtype(arr.dtype, np.floating):
        if not np.isfinite(arr).all():
            raise InvalidImageError("image array holds NaN or infinite values")
        return (np.clip(arr, 0, 1) * 255).round().astype(np.uint8)
    raise InvalidImageError(f"expected a uint8, uint16, bool or float image array, got dtype {arr.dtype}")


def _gray_to_rgb(gray: np.ndarray) -> np.ndarray:
    return np.repeat(gray[:, :, None], 3, axis=2)


#: a drawing on transparent paper whose opaque pixels cover less than this share of it is lines only...
LINE_DRAWING_SHARE = 0.3
#: ...and light lines where their mean grey level is above this (cyan is 179, mid grey 128)
LIGHT_LINES = 160


def _composite(rgba: np.ndarray) -> np.ndarray:
    """Transparent paper is white paper. A drawing of light lines (a CAD export in a light layer
    colour, drawn to be seen on a dark screen) is read as its negative: put on black paper and
    inverted, so its lines come out dark on white (cyan lines put on white would be as light as
    70 % grey)."""
    alpha = rgba[:, :, 3:4].astype(np.float32) / 255
    ink = rgba[:, :, :3].astype(np.float32) * alpha  # the drawing on black paper
    drawn = alpha[:, :, 0] > 0.5
    if 0 < drawn.mean() < LINE_DRAWING_SHARE:
        lum = rgba[:, :, :3][drawn].astype(np.float32) @ np.float32([0.299, 0.587, 0.114])
        if lum.mean() > LIGHT_LINES:
            return (255 - ink).round().astype(np.uint8)
    return (ink + 255 * (1 - alpha)).round().astype(np.uint8)


def light_paper(rgb: np.ndarray) -> np.ndarray:
    """``rgb`` as dark ink on light paper: a plan drawn light on dark paper (a blueprint, a CAD screen's
    dark theme) comes back as its negative, any other as it is. Every segmenter and OCR backend reads
    dark strokes on a light ground."""
    return 255 - rgb if light_strokes(rgb) > 1.0 else rgb


def light_strokes(rgb: np.ndarray) -> float:
    """How many more of a plan's stroke pixels are lighter than its paper (the commonest grey level)
    than darker, counted by more than 40 levels within 2 px of an edge, on a copy at most 512 px a side:
    a white margin round dark grey paper counts only along its edge. Over R3D, CVC-FP, CubiCasa5K,
    real-dev and the synthetic styles (dark grey paper included) at most 0.15; their negatives 6.8
    or more."""
    import cv2

    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise InvalidImageError(f"expected an (H, W, 3) uint8 RGB array, got {rgb.dtype} {rgb.shape}")
    scale = min(1.0, 512 / max(rgb.shape[:2]))
    lum = cv2.cvtColor(cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA), cv2.COLOR_RGB2GRAY)
    hist = np.bincount(cv2.GaussianBlur(lum, (0, 0), 1).ravel(), minlength=256)
    paper = int(np.argmax(np.convolve(hist, np.ones(9), mode="same")))
    near_edge = cv2.dilate(cv2.Canny(lum, 50, 150), np.ones((5, 5), np.uint8)) > 0
    diff = lum.astype(np.int16) - paper
    return float(((diff > 40) & near_edge).sum()) / max(1.0, float(((diff < -40) & near_edge).sum()))


def level_paper(rgb: np.ndarray, *, min_share: float = 0.2, darkest: int = 48) -> np.ndarray:
    """``rgb`` brightened so that its paper is white: the paper is the darkest grey level (at least
    ``darkest``) that covers ``min_share`` of the plan, so a plan drawn on grey paper (some of R3D) looks
    like the white-paper plans a network was trained on; plans on near-white paper (240+) come back
    unchanged."""
    import cv2

    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise InvalidImageError(f"level_paper expects an (H, W, 3) uint8 RGB array, got {rgb.dtype} {rgb.shape}")
    lum = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    hist = np.bincount(lum.ravel(), minlength=256).astype(np.float64)
    share = np.convolve(hist, np.ones(5), mode="same") / lum.size  # a level and its neighbours
    levels = np.nonzero(share[darkest:] >= min_share)[0] + darkest
    if not len(levels) or levels[0] >= 240:  # white enough already
        return rgb
    lo = max(darkest, levels[0] - 2)
    paper = lo + int(np.argmax(hist[lo:levels[0] + 3]))  # the peak level in that window
    gain = 255.0 / paper
    return np.clip(rgb.astype(np.float32) * gain, 0, 255).astype(np.uint8)


def paper_background(lum: np.ndarray, *, side: int = 1024) -> np.ndarray:
    """(H, W) uint8: the paper each pixel of a luminance image lies on, strokes taken away. A closing
    wider than any stroke (a 64th of the plan's longer side, at least 9 px) leaves the paper, room fills
    and tint under them; found on a copy at most ``side`` px a side and brought back up (it varies slowly)."""
    import cv2

    if lum.ndim != 2 or lum.dtype != np.uint8:
        raise InvalidImageError(f"paper_background expects an (H, W) uint8 luminance array, got {lum.dtype} {lum.shape}")
    h, w = lum.shape
    scale = min(1.0, side / max(h, w))
    small = lum if scale == 1.0 else cv2.resize(lum, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    k = max(9, round(max(small.shape) / 64)) | 1
    bg = cv2.morphologyEx(small, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_RECT, (k, k)))
    if scale != 1.0:
        bg = cv2.resize(bg, (w, h), interpolation=cv2.INTER_LINEAR)
    return np.maximum(bg, 1)


def flattened(rgb: np.ndarray) -> np.ndarray:
    """(H, W) uint8: the luminance of ``rgb`` over its :func:`paper_background`, so every stroke is as dark
    against white as it is against the fill or tint it lies on, and fills and tint are white."""
    import cv2

    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise InvalidImageError(f"flattened expects an (H, W, 3) uint8 RGB array, got {rgb.dtype} {rgb.shape}")
    lum = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    return cv2.divide(lum, paper_background(lum), scale=255)  # saturates at white


def faint_ink(rgb: np.ndarray, *, faint: int = 180, min_share: float = 0.001, side: int = 2048) -> float | None:
    """The grey level of a plan's lines (the median of the strokes on straight runs of 25 px or more, on
    the plan :func:`flattened`, at most ``side`` px a side) where it is lighter than ``faint`` (lines drawn
    in light grey, as on a CAD export or a faint scan, on white paper or on room fills), else None; None
    too where under ``min_share`` of the plan is such line. Text is dark on many faint plans, so lines,
    not all strokes, say how dark a plan is drawn. Measured: R3D train at most 100 (none over 180), CVC-FP's
    training plans 0-69 but its 42 MP grey scans (``image0*``) 188-200; real-dev's estate-agent plans up to
    178, its faint CubiCasa scan 185; synthetic faint plans 104-219, grey 150-174, blurred black outlines
    on room fills (a hospital preset) 173, so ``faint`` is 180."""
    import cv2

    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise InvalidImageError(f"expected an (H, W, 3) uint8 RGB array, got {rgb.dtype} {rgb.shape}")
    scale = min(1.0, side / max(rgb.shape[:2]))
    if scale < 1.0:
        rgb = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    lum = flattened(rgb)
    strokes = (lum < 225).astype(np.uint8)
    lines = cv2.morphologyEx(strokes, cv2.MORPH_OPEN, np.ones((1, 25), np.uint8)) | \
        cv2.morphologyEx(strokes, cv2.MORPH_OPEN, np.ones((25, 1), np.uint8))
    on_lines = lum[lines.astype(bool)]
    if on_lines.size < min_share * lum.size:
        return None
    ink = float(np.median(on_lines))
    return ink if ink > faint else None


def darken_ink(rgb: np.ndarray, *, target: int = 40) -> np.ndarray:
    """``rgb`` :func:`flattened` (in grey) and its tones stretched from white so that its :func:`faint_ink`
    level becomes ``target``, so a faint drawing, on white paper or on room fills, looks like the
    black-ink plans a segmenter knows; a plan whose ink is not faint comes back as it is."""
    import cv2

    ink = faint_ink(rgb)
    if ink is None:
        return rgb
    gain = (255.0 - target) / (255.0 - ink)
    tones = np.clip(255.0 - (255.0 - np.arange(256)) * gain, 0, 255).astype(np.uint8)
    return cv2.cvtColor(cv2.LUT(flattened(rgb), tones), cv2.COLOR_GRAY2RGB)


def write_atomic(path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file, so a failure leaves no partial file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def encode_png(array: np.ndarray) -> bytes:
    """PNG bytes of an (H, W) uint8 or (H, W, 3) uint8 RGB array; deterministic for equal input."""
    import cv2

    arr = np.asarray(array)
    if arr.dtype != np.uint8 or arr.ndim not in (2, 3):
        raise InvalidImageError(f"expected an (H, W) or (H, W, 3) uint8 array, got {arr.dtype} {arr.shape}")
    if arr.ndim == 3:
        arr = cv2.cvtColor(arr, cv2.COLOR_RGB2BGR)
    ok, buf = cv2.imencode(".png", arr)
    if not ok:
        raise InvalidImageError("PNG encoding failed")
    return buf.tobytes()


def save_png(path, array: np.ndarray) -> None:
    """Write an array as PNG, atomically."""
    write_atomic(path, encode_png(array))


def load_mask(path) -> np.ndarray:
    """Read a single-channel label PNG as an (H, W) uint8 array, unchanged values."""
    import cv2

    path = Path(path)
    if not path.is_file():
        raise InvalidImageError(f"{path}: no such mask file")
    arr = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if arr is None:
        raise InvalidImageError(f"{path}: not a readable image")
    if arr.ndim == 3:
        arr = arr[:, :, 0]
    return arr.astype(np.uint8)
