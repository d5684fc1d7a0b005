"""Fast-SCNN's hyper-parameters: the ONE place where their defaults are defined (torch-free).

The config is saved as JSON in the weights file's ``__metadata__["config"]``; the C++ engine
(nn/fast_scnn.hpp) reads it from there and has no defaults of its own.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from .json_config import JsonConfig
from .semantic_classes import SEMANTIC_CLASSES

#: Value of ``__metadata__["architecture"]`` of a Fast-SCNN weights file.
ARCHITECTURE = "trav_costmap.FastSCNN"
#: Version of the Fast-SCNN weights format; bump when names, layout or config keys change.
FORMAT_VERSION = 1


@dataclass
class FastScnnConfig(JsonConfig):
    """Hyper-parameters of Fast-SCNN (defaults: the paper's network)."""

    #: output classes (the semantic table: class id = output channel)
    num_classes: int = len(SEMANTIC_CLASSES)
    #: channels of the learning-to-downsample convs (conv, DSConv, DSConv)
    downsample_channels: List[int] = field(default_factory=lambda: [32, 48, 64])
    #: output channels of the three bottleneck groups of the global feature extractor
    block_channels: List[int] = field(default_factory=lambda: [64, 96, 128])
    #: bottlenecks per group
    block_repeats: List[int] = field(default_factory=lambda: [3, 3, 3])
    #: stride of each group's first bottleneck
    block_strides: List[int] = field(default_factory=lambda: [2, 2, 1])
    #: expansion factor t of the bottlenecks
    expansion: int = 6
    #: output bins of the pyramid pooling (adaptive average pooling to b x b)
    pyramid_bins: List[int] = field(default_factory=lambda: [1, 2, 3, 6])
    #: channels of the pyramid pooling output, the feature fusion and the classifier
    fusion_channels: int = 128
    #: per-channel input normalisation of RGB in [0, 1]: x' = (x - mean) / std, inside the network
    input_mean: List[float] = field(default_factory=lambda: [0.5, 0.5, 0.5])
    input_std: List[float] = field(default_factory=lambda: [0.25, 0.25, 0.25])
    #: batch-norm epsilon (folded into the convolutions by the C++ engine)
    bn_eps: float = 1e-5

    def validate(self) -> None:
        """Raises ValueError naming the first inconsistent field."""
        if self.num_classes < 2:
            raise ValueError("num_classes must be >= 2")
        if len(self.downsample_channels) != 3 or any(c < 1 for c in self.downsample_channels):
            raise ValueError("downsample_channels needs three positive entries")
        n = len(self.block_channels)
        if n < 1 or len(self.block_repeats) != n or len(self.block_strides) != n:
            raise ValueError("block_channels, block_repeats and block_strides need the same number of entries")
        if any(c < 1 for c in self.block_channels) or any(r < 1 for r in self.block_repeats):
            raise ValueError("block_channels and block_repeats must be >= 1")
        if any(s not in (1, 2) for s in self.block_strides):
            raise ValueError("block_strides must be 1 or 2")
        if self.expansion < 1 or self.fusion_channels < 1:
            raise ValueError("expansion and fusion_channels must be >= 1")
        if not self.pyramid_bins or any(b < 1 for b in self.pyramid_bins):
            raise ValueError("pyramid_bins needs positive entries")
        if self.block_channels[-1] % len(self.pyramid_bins) != 0:
            raise ValueError("the last block's channels must divide by the number of pyramid levels")
        if len(self.input_mean) != 3 or len(self.input_std) != 3 or any(s <= 0 for s in self.input_std):
            raise ValueError("input_mean and input_std need three entries, std > 0")
