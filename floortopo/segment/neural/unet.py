"""A light U-Net (Ronneberger et al. 2015): the network that trains on two CPU cores in a session.

CEFRN costs several seconds a training step on these machines; a plain U-Net with 16 channels at
full resolution costs a fraction of that, so it can see many more drawing styles in the same time.
"""

from __future__ import annotations

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import DoubleConv


class UNet(nn.Module):
    """Encoder of ``depth`` stages (``base`` channels doubling each, max-pooled), a decoder that
    up-samples and concatenates the encoder's stage of the same size, a 1x1 head."""

    def __init__(self, *, in_channels: int = 3, classes: int = 3, base: int = 16, depth: int = 5):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, base=base, depth=depth)
        ch = [base * 2 ** r for r in range(depth)]
        self.enc = nn.ModuleList(DoubleConv(in_channels if r == 0 else ch[r - 1], ch[r]) for r in range(depth))
        self.dec = nn.ModuleList(DoubleConv(ch[r] + ch[r + 1], ch[r]) for r in range(depth - 1))
        self.head = nn.Conv2d(ch[0], classes, 1)

    def forward(self, x):
        skips, h = [], x
        for r, block in enumerate(self.enc):
            h = block(h if r == 0 else F.max_pool2d(h, 2))
            skips.append(h)
        for r in range(len(self.dec) - 1, -1, -1):
            up = F.interpolate(h, size=skips[r].shape[-2:], mode="bilinear", align_corners=False)
            h = self.dec[r](torch.cat([skips[r], up], dim=1))
        self.aux = []
        return F.log_softmax(self.head(h), dim=1)
