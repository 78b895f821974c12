"""CEFRN: the context-enhanced full-resolution network (PAPER.md §1).

A nested U-shape over rows r = 0..depth-1 (resolution 1/2^r) and columns c: column 0 is the
encoder; a decoder node x(r, c) takes the row's earlier nodes (dense skips) and the up-sampled
x(r+1, c-1) through a block (MRB, or the ablation's parallel 3/5/7 convs), then a feature fusion
block joins it with its column neighbours x(r-1, c) (down-sampled) and x(r+1, c) (up-sampled).
The deepest encoder node carries the position attention module. Two-dimensional deep
supervision fuses the full-resolution row (P_f) and the decoder's side outputs (P_s):
P = 0.5 P_f + 0.5 P_s.
"""

from __future__ import annotations

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import FFB, MRB, PAM, ParallelConvBlock, conv_bn


class CEFRN(nn.Module):
    def __init__(self, *, in_channels: int = 3, classes: int = 3, base: int = 16, depth: int = 5,
                 tdds: bool = True, mrb: bool = True, pam: bool = True, dropout: float = 0.2,
                 pam_tokens: int = 1024):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, base=base, depth=depth, tdds=tdds, mrb=mrb,
                           pam=pam, dropout=dropout, pam_tokens=pam_tokens)
        self.depth, self.tdds = depth, tdds
        ch = [base * 2 ** r for r in range(depth)]
        block = MRB if mrb else ParallelConvBlock
        self.stem = conv_bn(in_channels, ch[0])
        self.encoder = nn.ModuleList(block(ch[0] if r == 0 else ch[r - 1], ch[r], dropout=dropout) for r in range(depth))
        self.pam = PAM(ch[-1], max_tokens=pam_tokens) if pam else nn.Identity()
        self.nodes = nn.ModuleDict()
        self.fuse = nn.ModuleDict()
        for c in range(1, depth):
            rows = depth - c
            for r in range(rows):
                self.nodes[f"{r}_{c}"] = block(ch[r] * c + ch[r + 1], ch[r], dropout=dropout)
                cin = ch[r] + (ch[r - 1] if r > 0 else 0) + (ch[r + 1] if r + 1 < rows else 0)
                self.fuse[f"{r}_{c}"] = FFB(cin, ch[r])
        if tdds:  # bottlenecks 8*base wide; side outputs 2*base channels each
            neck, side = 8 * base, 2 * base
            self.detail = nn.Sequential(conv_bn(ch[0] * (depth - 1), neck), nn.Conv2d(neck, classes, 1))
            self.sides = nn.ModuleList(nn.Conv2d(ch[r], side, 1) for r in range(1, depth))
            self.context = nn.Sequential(conv_bn(side * (depth - 1), neck), nn.Conv2d(neck, classes, 1))
        else:
            self.head = nn.Conv2d(ch[0], classes, 1)

    def forward(self, x):
        """Log-probabilities (N, classes, H, W); in training also ``self.aux`` = [P_f, P_s] logits."""
        size = x.shape[-2:]
        grid = {}
        h = self.stem(x)
        for r in range(self.depth):
            h = self.encoder[r](h if r == 0 else F.max_pool2d(h, 2))
            grid[(r, 0)] = h
        grid[(self.depth - 1, 0)] = self.pam(grid[(self.depth - 1, 0)])
        for c in range(1, self.depth):
            rows = self.depth - c
            pre = {}
            for r in range(rows):
                below = F.interpolate(grid[(r + 1, c - 1)], size=grid[(r, 0)].shape[-2:], mode="bilinear",
                                      align_corners=False)
                pre[r] = self.nodes[f"{r}_{c}"](torch.cat([grid[(r, k)] for k in range(c)] + [below], dim=1))
            for r in range(rows):
                grid[(r, c)] = self.fuse[f"{r}_{c}"](pre[r], pre.get(r - 1), pre.get(r + 1))
        if not self.tdds:
            self.aux = []
            return F.log_softmax(self.head(grid[(0, self.depth - 1)]), dim=1)
        p_f = self.detail(torch.cat([grid[(0, c)] for c in range(1, self.depth)], dim=1))
        sides = [F.interpolate(self.sides[r - 1](grid[(r, self.depth - 1 - r)]), size=size, mode="bilinear",
                               align_corners=False) for r in range(1, self.depth)]
        p_s = self.context(torch.cat(sides, dim=1))
        self.aux = [p_f, p_s]
        prob = 0.5 * F.softmax(p_f, dim=1) + 0.5 * F.softmax(p_s, dim=1)
        return torch.log(prob.clamp_min(1e-8))
