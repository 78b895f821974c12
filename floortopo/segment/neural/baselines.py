"""The paper's baselines, written here: segmentation_models_pytorch has UNet++ and DeepLabV3+ but
needs torchvision, whose PyPI wheel does not load beside the CPU torch this project pins.

Every network returns log-probabilities (N, classes, H, W) and sets ``self.aux`` (extra logits
for deep supervision or auxiliary tasks; empty when there are none).
"""

from __future__ import annotations

import torch
from torch import nn
import torch.nn.functional as F

from .blocks import DoubleConv, conv_bn


def _up(x, ref):
    return F.interpolate(x, size=ref.shape[-2:], mode="bilinear", align_corners=False)


class UNetPP(nn.Module):
    """UNet++ (Zhou et al. 2018): nested dense skips, VGG blocks, filters 32..512."""

    def __init__(self, *, in_channels: int = 3, classes: int = 3, base: int = 32, depth: int = 5):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, base=base, depth=depth)
        ch = [base * 2 ** r for r in range(depth)]
        self.depth = depth
        self.enc = nn.ModuleList(DoubleConv(in_channels if r == 0 else ch[r - 1], ch[r]) for r in range(depth))
        self.nodes = nn.ModuleDict({f"{r}_{c}": DoubleConv(ch[r] * c + ch[r + 1], ch[r])
                                    for c in range(1, depth) for r in range(depth - c)})
        self.head = nn.Conv2d(ch[0], classes, 1)

    def forward(self, x):
        grid = {}
        h = x
        for r in range(self.depth):
            h = self.enc[r](h if r == 0 else F.max_pool2d(h, 2))
            grid[(r, 0)] = h
        for c in range(1, self.depth):
            for r in range(self.depth - c):
                parts = [grid[(r, k)] for k in range(c)] + [_up(grid[(r + 1, c - 1)], grid[(r, 0)])]
                grid[(r, c)] = self.nodes[f"{r}_{c}"](torch.cat(parts, dim=1))
        self.aux = []
        return F.log_softmax(self.head(grid[(0, self.depth - 1)]), dim=1)


class UNet3P(nn.Module):
    """UNet3+ (Huang et al. 2020): full-scale skip connections into every decoder stage, filters
    64..1024, 64 channels from each scale, and a multi-class head (softmax, not sigmoid)."""

    def __init__(self, *, in_channels: int = 3, classes: int = 3, base: int = 64, cat: int = 64):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, base=base, cat=cat)
        ch = [base * 2 ** r for r in range(5)]
        up = cat * 5
        self.enc = nn.ModuleList(DoubleConv(in_channels if r == 0 else ch[r - 1], ch[r]) for r in range(5))
        # decoder stage d (3..0) gathers every encoder scale <= d and every decoder scale > d
        self.links = nn.ModuleDict()
        for d in range(4):
            for s in range(5):
                cin = ch[s] if s <= d or s == 4 else up
                self.links[f"{d}_{s}"] = conv_bn(cin, cat)
        self.fuse = nn.ModuleList(conv_bn(up, up) for _ in range(4))
        self.head = nn.Conv2d(up, classes, 1)

    def forward(self, x):
        enc, h = [], x
        for r in range(5):
            h = self.enc[r](h if r == 0 else F.max_pool2d(h, 2))
            enc.append(h)
        dec = {4: enc[4]}
        for d in range(3, -1, -1):
            ref = enc[d]
            parts = []
            for s in range(5):
                src = enc[s] if s <= d else dec[s]
                if s < d:
                    src = F.max_pool2d(src, 2 ** (d - s))
                elif s > d:
                    src = _up(src, ref)
                parts.append(self.links[f"{d}_{s}"](src))
            dec[d] = self.fuse[d](torch.cat(parts, dim=1))
        self.aux = []
        return F.log_softmax(self.head(dec[0]), dim=1)


class VGG16Encoder(nn.Module):
    CFG = [(64, 2), (128, 2), (256, 3), (512, 3), (512, 3)]

    def __init__(self, in_channels: int = 3):
        super().__init__()
        stages, cin = [], in_channels
        for cout, n in self.CFG:
            layers = []
            for i in range(n):
                layers += [nn.Conv2d(cin if i == 0 else cout, cout, 3, padding=1), nn.ReLU(inplace=True)]
            stages.append(nn.Sequential(*layers))
            cin = cout
        self.stages = nn.ModuleList(stages)

    def forward(self, x):
        feats = []
        for i, stage in enumerate(self.stages):
            x = stage(x if i == 0 else F.max_pool2d(x, 2))
            feats.append(x)
        return feats


class DFPRNet(nn.Module):
    """DFPR-like multi-task network (DeepFloorplan, Zeng et al. 2019): a VGG-16 encoder, a
    room-boundary decoder (background / wall / opening: the segmentation output) and a room-type
    decoder whose features are gated by the boundary decoder's (room-boundary-guided attention).
    ``self.aux`` holds the room-type logits (``room_classes``) for the multi-task loss."""

    def __init__(self, *, in_channels: int = 3, classes: int = 3, room_classes: int = 8):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, room_classes=room_classes)
        self.encoder = VGG16Encoder(in_channels)
        widths = [512, 384, 192, 96, 48]
        skips = [512, 256, 128, 64]
        self.boundary = nn.ModuleList()
        self.room = nn.ModuleList()
        self.gates = nn.ModuleList()
        cin = 512
        for w, s in zip(widths[1:], skips):
            self.boundary.append(nn.Sequential(conv_bn(cin + s, w), conv_bn(w, w)))
            self.room.append(nn.Sequential(conv_bn(cin + s, w), conv_bn(w, w)))
            self.gates.append(nn.Conv2d(w, w, 1))
            cin = w
        self.boundary_head = nn.Conv2d(cin, classes, 1)
        self.room_head = nn.Conv2d(cin, room_classes, 1)

    def forward(self, x):
        feats = self.encoder(x)
        b = r = feats[-1]
        for i, skip in enumerate(reversed(feats[:-1])):
            b = self.boundary[i](torch.cat([_up(b, skip), skip], dim=1))
            r = self.room[i](torch.cat([_up(r, skip), skip], dim=1))
            r = r * torch.sigmoid(self.gates[i](b))  # boundary features guide the room features
        self.aux = [self.room_head(r)]
        return F.log_softmax(self.boundary_head(b), dim=1)


class Bottleneck(nn.Module):
    expansion = 4

    def __init__(self, cin: int, width: int, stride: int = 1, dilation: int = 1):
        super().__init__()
        cout = width * self.expansion
        self.body = nn.Sequential(
            nn.Conv2d(cin, width, 1, bias=False), nn.BatchNorm2d(width), nn.ReLU(inplace=True),
            nn.Conv2d(width, width, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
            nn.BatchNorm2d(width), nn.ReLU(inplace=True),
            nn.Conv2d(width, cout, 1, bias=False), nn.BatchNorm2d(cout))
        self.skip = nn.Identity() if stride == 1 and cin == cout else nn.Sequential(
            nn.Conv2d(cin, cout, 1, stride=stride, bias=False), nn.BatchNorm2d(cout))

    def forward(self, x):
        return F.relu(self.body(x) + self.skip(x))


class ResNet(nn.Module):
    """ResNet (He et al. 2016) with output stride 16: the last stage dilated instead of strided."""

    def __init__(self, layers=(3, 4, 23, 3), in_channels: int = 3):
        super().__init__()
        self.stem = nn.Sequential(nn.Conv2d(in_channels, 64, 7, 2, 3, bias=False), nn.BatchNorm2d(64),
                                  nn.ReLU(inplace=True), nn.MaxPool2d(3, 2, 1))
        stages, cin = [], 64
        for i, (n, width) in enumerate(zip(layers, (64, 128, 256, 512))):
            stride = 1 if i in (0, 3) else 2
            dilation = 2 if i == 3 else 1
            blocks = [Bottleneck(cin, width, stride, dilation)]
            cin = width * 4
            blocks += [Bottleneck(cin, width, 1, dilation) for _ in range(n - 1)]
            stages.append(nn.Sequential(*blocks))
        self.stages = nn.ModuleList(stages)

    def forward(self, x):
        x = self.stem(x)
        low = self.stages[0](x)
        x = low
        for stage in self.stages[1:]:
            x = stage(x)
        return low, x


def separable(cin: int, cout: int, dilation: int = 1) -> nn.Sequential:
    """Depthwise 3x3 (atrous) then pointwise 1x1, BN, ReLU — DeepLabV3+'s separable conv."""
    return nn.Sequential(nn.Conv2d(cin, cin, 3, padding=dilation, dilation=dilation, groups=cin, bias=False),
                         nn.Conv2d(cin, cout, 1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class ASPP(nn.Module):
    def __init__(self, cin: int, cout: int = 256, rates=(6, 12, 18)):
        super().__init__()
        self.branches = nn.ModuleList([conv_bn(cin, cout, 1)] + [separable(cin, cout, r) for r in rates])
        self.pool = nn.Sequential(nn.AdaptiveAvgPool2d(1), nn.Conv2d(cin, cout, 1, bias=False), nn.ReLU(inplace=True))
        self.project = conv_bn(cout * (len(rates) + 2), cout, 1)

    def forward(self, x):
        parts = [b(x) for b in self.branches] + [self.pool(x).expand(-1, -1, *x.shape[-2:])]
        return self.project(torch.cat(parts, dim=1))


class DeepLabV3P(nn.Module):
    """DeepLabV3+ (Chen et al. 2018) on ResNet-101, output stride 16, separable ASPP and decoder."""

    def __init__(self, *, in_channels: int = 3, classes: int = 3, layers=(3, 4, 23, 3)):
        super().__init__()
        self.config = dict(in_channels=in_channels, classes=classes, layers=list(layers))
        self.backbone = ResNet(tuple(layers), in_channels)
        self.aspp = ASPP(2048)
        self.low = conv_bn(256, 48, 1)
        self.decoder = nn.Sequential(separable(256 + 48, 256), separable(256, 256))
        self.head = nn.Conv2d(256, classes, 1)

    def forward(self, x):
        low, deep = self.backbone(x)
        y = _up(self.aspp(deep), low)
        y = self.decoder(torch.cat([y, self.low(low)], dim=1))
        self.aux = []
        return F.log_softmax(F.interpolate(self.head(y), size=x.shape[-2:], mode="bilinear", align_corners=False), dim=1)
