"""Scan and print artefacts: slight skew, tint, blur, noise, JPEG; masks follow the geometry."""

from __future__ import annotations

import numpy as np


def degrade(drawing, rng):
    """Return (image, mask, labels, matrix): ``matrix`` is the 2x3 affine applied to the geometry."""
    import cv2

    image, mask, labels = drawing.image, drawing.mask, drawing.labels
    matrix = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    if rng.random() < 0.35:
        image, mask, labels, matrix = warp(image, mask, labels, float(rng.uniform(-1.5, 1.5)))
    image = image.astype(np.float32)
    if rng.random() < 0.3:
        image *= rng.uniform(0.88, 1.0, 3)
    if rng.random() < 0.5:
        image = cv2.GaussianBlur(image, (0, 0), float(rng.uniform(0.4, 1.0)))
    if rng.random() < 0.5:
        image += rng.normal(0, rng.uniform(1, 7), image.shape).astype(np.float32)
    image = np.clip(image, 0, 255).round().astype(np.uint8)
    if rng.random() < 0.5:
        quality = int(rng.integers(35, 86))
        ok, buf = cv2.imencode(".jpg", image[:, :, ::-1], [cv2.IMWRITE_JPEG_QUALITY, quality])
        image = np.ascontiguousarray(cv2.imdecode(buf, cv2.IMREAD_COLOR)[:, :, ::-1])
    return image, mask, labels, matrix


def warp(image, mask, labels, angle: float):
    """The picture and its truth rotated by ``angle`` degrees about the centre (paper fills the
    corners); returns (image, mask, labels, matrix), ``matrix`` the 2x3 affine of the geometry."""
    import cv2

    h, w = mask.shape
    matrix = cv2.getRotationMatrix2D((w / 2, h / 2), angle, 1.0)
    paper = tuple(int(v) for v in image[1, 1])
    image = cv2.warpAffine(image, matrix, (w, h), flags=cv2.INTER_LINEAR, borderValue=paper)
    mask = cv2.warpAffine(mask, matrix, (w, h), flags=cv2.INTER_NEAREST, borderValue=0)
    labels = cv2.warpAffine(labels.astype(np.float32), matrix, (w, h), flags=cv2.INTER_NEAREST,
                            borderValue=0).astype(np.int32)
    return image, mask, labels, matrix
