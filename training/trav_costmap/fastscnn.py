"""Fast-SCNN (Poudel et al., 2019) for the simulator's RGB images, and its hyper-parameters.

The layout follows the paper's Table 1-3: learning to downsample (conv 3x3/2, two depthwise-separable
convs /2), global feature extractor (three groups of inverted-residual bottlenecks, expansion t, then
pyramid pooling to 1, 2, 3, 6 bins), feature fusion (the 1/32 features upsampled to 1/8, a depthwise
conv, 1x1 projections of both branches, sum, ReLU) and the classifier (two depthwise-separable convs
and a 1x1 conv to the classes), bilinear upsampling with align_corners=True as in the reference
PyTorch implementation. The classes are the project's semantic table (semantic_classes.py).

The hyper-parameters are FastScnnConfig (fastscnn_config.py, the one place of their defaults); they
travel as JSON in the weights file's ``__metadata__["config"]``, where the C++ engine reads them.
"""
from __future__ import annotations

from typing import Dict, List

import torch
import torch.nn.functional as F
from torch import nn

from .fastscnn_config import ARCHITECTURE, FORMAT_VERSION, FastScnnConfig

__all__ = ["ARCHITECTURE", "FORMAT_VERSION", "FastScnnConfig", "FastSCNN", "export", "load"]

def conv_bn(cin: int, cout: int, k: int, stride: int = 1, groups: int = 1, relu: bool = True) -> nn.Sequential:
    """conv (no bias) + BN [+ ReLU]; names .0 (conv), .1 (bn) in the state_dict."""
    layers: List[nn.Module] = [nn.Conv2d(cin, cout, k, stride, k // 2, groups=groups, bias=False), nn.BatchNorm2d(cout)]
    if relu:
        layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class DSConv(nn.Module):
    """Depthwise-separable conv: depthwise 3x3 (stride) + BN + ReLU, pointwise 1x1 + BN + ReLU."""

    def __init__(self, cin: int, cout: int, stride: int) -> None:
        super().__init__()
        self.dw = conv_bn(cin, cin, 3, stride, groups=cin)
        self.pw = conv_bn(cin, cout, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.pw(self.dw(x))


class Bottleneck(nn.Module):
    """Inverted residual (MobileNetV2): 1x1 expand + ReLU, depthwise 3x3 (stride) + ReLU, 1x1 project
    (linear); residual when stride 1 and cin == cout."""

    def __init__(self, cin: int, cout: int, stride: int, t: int) -> None:
        super().__init__()
        self.residual = stride == 1 and cin == cout
        self.expand = conv_bn(cin, cin * t, 1)
        self.dw = conv_bn(cin * t, cin * t, 3, stride, groups=cin * t)
        self.project = conv_bn(cin * t, cout, 1, relu=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.project(self.dw(self.expand(x)))
        return x + y if self.residual else y


class PyramidPooling(nn.Module):
    """Adaptive average pooling to b x b per level, 1x1 conv (c -> c / levels) + BN + ReLU, bilinear
    upsampling back (align_corners=True), concatenation [x, level 1, ...] and 1x1 conv (2c -> out)."""

    def __init__(self, c: int, out: int, bins: List[int]) -> None:
        super().__init__()
        self.bins = list(bins)
        self.levels = nn.ModuleList([conv_bn(c, c // len(bins), 1) for _ in bins])
        self.out = conv_bn(2 * c, out, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        size = x.shape[2:]
        feats = [x] + [F.interpolate(lvl(F.adaptive_avg_pool2d(x, b)), size, mode="bilinear", align_corners=True)
                       for b, lvl in zip(self.bins, self.levels)]
        return self.out(torch.cat(feats, dim=1))


class FastSCNN(nn.Module):
    def __init__(self, config: FastScnnConfig | None = None) -> None:
        super().__init__()
        self.config = config or FastScnnConfig()
        cfg = self.config
        cfg.validate()
        d = cfg.downsample_channels
        self.register_buffer("input_mean", torch.tensor(cfg.input_mean).view(1, 3, 1, 1), persistent=False)
        self.register_buffer("input_std", torch.tensor(cfg.input_std).view(1, 3, 1, 1), persistent=False)
        # learning to downsample
        self.conv1 = conv_bn(3, d[0], 3, 2)
        self.ds1 = DSConv(d[0], d[1], 2)
        self.ds2 = DSConv(d[1], d[2], 2)
        # global feature extractor
        blocks: List[nn.Module] = []
        cin = d[2]
        for cout, reps, stride in zip(cfg.block_channels, cfg.block_repeats, cfg.block_strides):
            for r in range(reps):
                blocks.append(Bottleneck(cin, cout, stride if r == 0 else 1, cfg.expansion))
                cin = cout
        self.blocks = nn.Sequential(*blocks)
        f = cfg.fusion_channels
        self.ppm = PyramidPooling(cin, f, cfg.pyramid_bins)
        # feature fusion
        self.ffm_dw = conv_bn(f, f, 3, groups=f)
        self.ffm_low = conv_bn(f, f, 1, relu=False)
        self.ffm_high = conv_bn(d[2], f, 1, relu=False)
        # classifier
        self.cls1 = DSConv(f, f, 1)
        self.cls2 = DSConv(f, f, 1)
        self.dropout = nn.Dropout(0.1)
        self.head = nn.Conv2d(f, cfg.num_classes, 1)

    def features(self, x: torch.Tensor) -> Dict[str, torch.Tensor]:
        """Intermediate outputs by name (for the golden tests): x is RGB in [0, 1], N x 3 x H x W."""
        out: Dict[str, torch.Tensor] = {}
        x = (x - self.input_mean) / self.input_std
        out["conv1"] = x = self.conv1(x)
        out["ds1"] = x = self.ds1(x)
        out["ds2"] = high = self.ds2(x)
        out["blocks"] = x = self.blocks(high)
        out["ppm"] = low = self.ppm(x)
        low = F.interpolate(low, high.shape[2:], mode="bilinear", align_corners=True)
        out["fusion"] = x = F.relu(self.ffm_low(self.ffm_dw(low)) + self.ffm_high(high))
        out["cls2"] = x = self.cls2(self.cls1(x))
        out["logits_low"] = x = self.head(self.dropout(x))
        return out

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """N x 3 x H x W RGB in [0, 1] -> N x classes x H x W logits at the input's resolution."""
        low = self.features(x)["logits_low"]
        return F.interpolate(low, x.shape[2:], mode="bilinear", align_corners=True)


def export(model: FastSCNN, path: str, dtype: str = "F32") -> None:
    """Writes `model` with its config in __metadata__; dtype F32 or F16."""
    from .export import save_weights
    tensors = {k: v for k, v in model.state_dict().items() if not k.endswith("num_batches_tracked")}
    save_weights(path, tensors, model.config.to_json(), ARCHITECTURE, FORMAT_VERSION, dtype)


def load(path: str) -> FastSCNN:
    """Rebuilds a FastSCNN (fp32, eval mode) from a file written by export()."""
    from .export import load_state, read_weights
    tensors, config = read_weights(path, ARCHITECTURE)
    return load_state(FastSCNN(FastScnnConfig.from_dict(config)), tensors, path)
