"""Segmentation metrics of the paper's Table I: per-class IoU, precision, recall and F-beta."""

from __future__ import annotations

import numpy as np

from .errors import ConfigError

BETA2 = 0.3  #: the paper's beta squared


def confusion(pred: np.ndarray, truth: np.ndarray, n_classes: int = 3) -> np.ndarray:
    """(n, n) counts, rows truth, columns prediction. Both maps must have the same shape."""
    pred, truth = np.asarray(pred), np.asarray(truth)
    if pred.shape != truth.shape:
        raise ConfigError(f"prediction shape {pred.shape} differs from truth shape {truth.shape}")
    if pred.size and (pred.max() >= n_classes or truth.max() >= n_classes or min(pred.min(), truth.min()) < 0):
        raise ConfigError(f"class indices must lie in [0, {n_classes}); map them first (to_paper_classes)")
    idx = truth.astype(np.int64).ravel() * n_classes + pred.astype(np.int64).ravel()
    return np.bincount(idx, minlength=n_classes * n_classes).reshape(n_classes, n_classes)


def scores(cm: np.ndarray, *, beta2: float = BETA2) -> dict:
    """Per-class ``iou``, ``precision``, ``recall``, ``fbeta`` arrays and their means ``miou``, ``mfbeta``.

    A class absent from both truth and prediction scores NaN and is left out of the means.
    """
    cm = np.asarray(cm, np.float64)
    tp = np.diag(cm)
    fp = cm.sum(0) - tp
    fn = cm.sum(1) - tp
    with np.errstate(divide="ignore", invalid="ignore"):
        iou = tp / (tp + fp + fn)
        precision = tp / (tp + fp)
        recall = tp / (tp + fn)
        fbeta = (1 + beta2) * precision * recall / (beta2 * precision + recall)
    fbeta = np.where((precision == 0) & (recall == 0), 0.0, fbeta)
    return {"iou": iou, "precision": precision, "recall": recall, "fbeta": fbeta,
            "miou": float(np.nanmean(iou)), "mfbeta": float(np.nanmean(fbeta))}
