"""The cost network's hyper-parameters: the ONE place where their defaults are defined.

The config is saved as JSON in the weights file's ``__metadata__["config"]``; the C++ engine reads it
from there (it has no defaults of its own), so a weights file always describes its own network.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

from .json_config import JsonConfig

#: Value of ``__metadata__["architecture"]``; the C++ loader refuses files without it.
ARCHITECTURE = "trav_costmap.CostNet"
#: Version of the weights format (names, layout and config keys); bump when any of them changes.
FORMAT_VERSION = 1


@dataclass
class CostNetConfig(JsonConfig):
    """Hyper-parameters of CostNet (launch_docs/method.md §6, §7)."""

    #: patch channels: semantic colour r, g, b [0..1], slope [deg], flatness [m], height difference [m], valid mask
    in_channels: int = 7
    #: patch side [cells] (1 m at 0.1 m cells)
    patch_size: int = 10
    #: channels of the first ResNet18 stage (torchvision: 64); the trunk's output has 8x this many features
    trunk_width: int = 64
    #: number m of Fourier frequencies per velocity component
    fourier_m: int = 16
    #: standard deviation sigma of the Fourier frequencies b_i ~ N(0, sigma^2) [1 / normalised velocity].
    #: The features are cos/sin(2 pi b_i v / scale): with sigma = 0.5 the typical period 1 / |b_i| is
    #: about 2.5 scales (the 95 % shortest about 1 scale), so they vary over the robot's whole speed
    #: range instead of every 0.1 m/s (sigma = 10), and the network's output is smooth in speed.
    fourier_sigma: float = 0.5
    #: (v, omega) are divided by these before the Fourier features [m/s, rad/s]: the vehicle's
    #: max_speed and max_yaw_rate (sim VehicleConfig; launch_docs/method.md §1), so 1 is the limit of each
    velocity_scale: List[float] = field(default_factory=lambda: [1.0, 2.0])
    #: False: the ablation "without omega" (Fourier features of the speed only)
    use_omega: bool = True
    #: widths of the velocity MLP's linear layers (each followed by ReLU)
    mlp_widths: List[int] = field(default_factory=lambda: [64, 64])
    #: False: the ablation "without LSTM" (the head reads the last step's concatenated features)
    use_lstm: bool = True
    #: LSTM hidden size
    lstm_hidden: int = 64
    #: trained sequence length T (patches along the line towards the predicted patch)
    seq_len: int = 5
    #: per-channel input normalisation x' = (x - mean) / std, applied inside the network
    input_mean: List[float] = field(default_factory=lambda: [0.5, 0.5, 0.5, 15.0, 0.02, 0.05, 0.5])
    input_std: List[float] = field(default_factory=lambda: [0.25, 0.25, 0.25, 15.0, 0.02, 0.05, 0.5])
    #: batch-norm epsilon (folded into the convolutions by the C++ engine)
    bn_eps: float = 1e-5

    def validate(self) -> None:
        """Raises ValueError naming the first inconsistent field."""
        if len(self.input_mean) != self.in_channels or len(self.input_std) != self.in_channels:
            raise ValueError("input_mean/input_std need in_channels entries")
        if any(s <= 0 for s in self.input_std):
            raise ValueError("input_std must be > 0")
        if len(self.velocity_scale) != 2 or any(s <= 0 for s in self.velocity_scale):
            raise ValueError("velocity_scale needs two positive entries")
        for name in ("in_channels", "patch_size", "trunk_width", "fourier_m", "lstm_hidden", "seq_len"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1")
        if not self.mlp_widths or any(w < 1 for w in self.mlp_widths):
            raise ValueError("mlp_widths needs at least one positive width")

    @property
    def feature_dim(self) -> int:
        """Number of CNN features (ResNet18: 8 x trunk_width)."""
        return 8 * self.trunk_width

    @property
    def fourier_dim(self) -> int:
        """Length of the Fourier feature vector: 4m, or 2m without omega."""
        return (4 if self.use_omega else 2) * self.fourier_m
