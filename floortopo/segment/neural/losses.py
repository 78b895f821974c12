"""Losses: the recall loss of eq. (5), cross-entropy, skeleton recall, and the deep-supervision sum."""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F


def recall_weights(pred: torch.Tensor, target: torch.Tensor, classes: int) -> torch.Tensor:
    """Per class, its false-negative rate FN / (TP + FN) on this batch (0 for absent classes).

    Not differentiated: the weights come from the current predictions (Tian et al. 2021).
    """
    with torch.no_grad():
        w = torch.zeros(classes, device=target.device)
        for c in range(classes):
            truth = target == c
            n = truth.sum()
            if n > 0:
                w[c] = ((pred != c) & truth).sum().float() / n.float()
    return w


def recall_loss(logp: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Cross-entropy with each pixel weighted by its true class's current false-negative rate.

    ``logp`` are log-probabilities (N, C, H, W); ``target`` class indices (N, H, W).
    """
    w = recall_weights(logp.argmax(1), target, logp.shape[1])
    nll = F.nll_loss(logp, target, reduction="none")
    return (w[target] * nll).mean()


def cross_entropy(logp: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    return F.nll_loss(logp, target)


def recall_and_ce(logp: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Recall loss plus plain cross-entropy: the recall term alone gives a well-found class (the
    background) almost no weight, so a door grows into the room beside it unpunished."""
    return recall_loss(logp, target) + cross_entropy(logp, target)


def skeleton_recall(logp: torch.Tensor, target: torch.Tensor, classes=(1, 2)) -> torch.Tensor:
    """Per class in ``classes``, one minus the share of its truth's skeleton (dilated to three pixels
    across) that the soft prediction covers (Kirchhoff et al., ECCV 2024, "Skeleton Recall Loss").

    A break of a few pixels in a thin wall costs the pixel losses little and joins two rooms in the
    map; on the skeleton the same break is a large share of the wall's length."""
    import cv2
    from skimage.morphology import skeletonize

    labels = target.detach().cpu().numpy()
    total = logp.new_zeros(())
    prob = logp.exp()
    for c in classes:
        skel = np.stack([cv2.dilate(skeletonize(t == c).astype(np.uint8), np.ones((3, 3), np.uint8)) & (t == c)
                         for t in labels]).astype(np.float32)
        n = float(skel.sum())
        if n > 0:
            weight = torch.from_numpy(skel).to(logp.device)
            total = total + 1.0 - (prob[:, c] * weight).sum() / n
    return total


def recall_ce_skeleton(logp: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """:func:`recall_and_ce` plus :func:`skeleton_recall` of walls and doors."""
    return recall_and_ce(logp, target) + skeleton_recall(logp, target)


LOSSES = {"recall": recall_loss, "ce": cross_entropy, "recall+ce": recall_and_ce,
          "recall+ce+skeleton": recall_ce_skeleton}


def supervised_loss(model, logp: torch.Tensor, target: torch.Tensor, *, kind: str = "recall",
                    room_target: torch.Tensor | None = None) -> torch.Tensor:
    """The main loss plus the deep-supervision sum over ``model.aux`` logits (P_f, P_s of TDDS).

    DFPR's auxiliary output is room types: it is scored against ``room_target`` when given.
    """
    fn = LOSSES[kind]
    total = fn(logp, target)
    for aux in getattr(model, "aux", []):
        if aux.shape[1] == logp.shape[1]:
            total = total + fn(F.log_softmax(aux.float(), dim=1), target)
        elif room_target is not None:
            total = total + cross_entropy(F.log_softmax(aux.float(), dim=1), room_target)
    return total
