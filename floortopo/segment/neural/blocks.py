"""Building blocks of CEFRN (and the conv units the baselines share)."""

from __future__ import annotations

import torch
from torch import nn
import torch.nn.functional as F


def conv_bn(cin: int, cout: int, k: int = 3, *, dilation: int = 1, dropout: float = 0.0) -> nn.Sequential:
    """k x k conv, BatchNorm, optional Dropout (after BN, as the paper's MRB), ReLU."""
    layers = [nn.Conv2d(cin, cout, k, padding=dilation * (k // 2), dilation=dilation, bias=False),
              nn.BatchNorm2d(cout)]
    if dropout:
        layers.append(nn.Dropout2d(dropout))
    layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class DoubleConv(nn.Sequential):
    """Two 3x3 conv-BN-ReLU (the UNet / UNet++ unit)."""

    def __init__(self, cin: int, cout: int):
        super().__init__(conv_bn(cin, cout), conv_bn(cout, cout))


class MRB(nn.Module):
    """Modified residual block: parallel branches of one, two and three cascaded 3x3 convs
    (receptive fields of 3x3, 5x5 and 7x7), each conv followed by BN, Dropout(0.2), ReLU; the
    branches (half the output width each) are concatenated, fused by a 1x1 conv and added to the
    input (projected by a 1x1 conv when widths differ)."""

    def __init__(self, cin: int, cout: int, *, dropout: float = 0.2):
        super().__init__()
        mid = max(1, cout // 2)
        self.branches = nn.ModuleList(
            nn.Sequential(*[conv_bn(cin if i == 0 else mid, mid, dropout=dropout) for i in range(depth)])
            for depth in (1, 2, 3))
        self.fuse = nn.Sequential(nn.Conv2d(3 * mid, cout, 1, bias=False), nn.BatchNorm2d(cout))
        self.skip = nn.Identity() if cin == cout else nn.Sequential(nn.Conv2d(cin, cout, 1, bias=False),
                                                                     nn.BatchNorm2d(cout))

    def forward(self, x):
        y = self.fuse(torch.cat([b(x) for b in self.branches], dim=1))
        return F.relu(y + self.skip(x))


class ParallelConvBlock(nn.Module):
    """The ablation's stand-in for MRB: true 3x3, 5x5 and 7x7 convs in parallel (full width),
    concatenated and fused by a 1x1 conv as in MRB, plus a residual connection (Table II, models
    without MRB)."""

    def __init__(self, cin: int, cout: int, *, dropout: float = 0.2):
        super().__init__()
        self.branches = nn.ModuleList(conv_bn(cin, cout, k, dropout=dropout) for k in (3, 5, 7))
        self.fuse = nn.Sequential(nn.Conv2d(3 * cout, cout, 1, bias=False), nn.BatchNorm2d(cout))
        self.skip = nn.Identity() if cin == cout else nn.Sequential(nn.Conv2d(cin, cout, 1, bias=False),
                                                                     nn.BatchNorm2d(cout))

    def forward(self, x):
        return F.relu(self.fuse(torch.cat([b(x) for b in self.branches], dim=1)) + self.skip(x))


class FFB(nn.Module):
    """Feature fusion block, eq. (1): the node, the down-sampled row above and the up-sampled row
    below (whichever exist: cases 1-3) are concatenated and passed through parallel 1x1, 3x3 and
    dilated (2) 3x3 convs whose outputs are summed."""

    def __init__(self, cin: int, cout: int):
        super().__init__()
        self.branches = nn.ModuleList([conv_bn(cin, cout, 1), conv_bn(cin, cout, 3), conv_bn(cin, cout, 3, dilation=2)])

    def forward(self, node, above=None, below=None):
        parts = [node]
        if above is not None:
            parts.append(F.max_pool2d(above, 2))
        if below is not None:
            parts.append(F.interpolate(below, size=node.shape[-2:], mode="bilinear", align_corners=False))
        x = torch.cat(parts, dim=1)
        return sum(b(x) for b in self.branches)


class PAM(nn.Module):
    """Position attention module (DANet): attention over all positions, gamma starts at 0.

    ``max_tokens`` caps the attended positions: larger maps are pooled to fit and the attention
    output is up-sampled back, so memory stays bounded (O(max_tokens^2)) on large plans.
    """

    def __init__(self, channels: int, *, max_tokens: int = 1024):
        super().__init__()
        self.query = nn.Conv2d(channels, max(1, channels // 8), 1)
        self.key = nn.Conv2d(channels, max(1, channels // 8), 1)
        self.value = nn.Conv2d(channels, channels, 1)
        self.project = nn.Conv2d(channels, channels, 1)  # output projection before the gamma-scaled sum
        self.gamma = nn.Parameter(torch.zeros(1))
        self.max_tokens = max_tokens

    def forward(self, x):
        n, c, h, w = x.shape
        src = x
        if h * w > self.max_tokens:
            s = (h * w / self.max_tokens) ** 0.5
            src = F.adaptive_avg_pool2d(x, (max(1, int(h / s)), max(1, int(w / s))))
        hh, ww = src.shape[-2:]
        q = self.query(src).flatten(2).transpose(1, 2)  # n, hw, c'
        k = self.key(src).flatten(2)  # n, c', hw
        attn = torch.softmax(torch.bmm(q, k), dim=-1)
        v = self.value(src).flatten(2)  # n, c, hw
        out = torch.bmm(v, attn.transpose(1, 2)).view(n, c, hh, ww)
        if (hh, ww) != (h, w):
            out = F.interpolate(out, size=(h, w), mode="bilinear", align_corners=False)
        return self.gamma * self.project(out) + x
