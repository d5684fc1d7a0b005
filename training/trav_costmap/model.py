"""CostNet: ResNet18 patch trunk + velocity Fourier-feature MLP + LSTM + sigmoid head (launch_docs/method.md §7).

The state_dict names are what the C++ engine (src/nn/cost_net.cpp) looks up, e.g.
``trunk.layer2.0.downsample.0.weight``, ``velocity_mlp.2.bias``, ``lstm.weight_ih_l0``, ``head.weight``.
"""
from __future__ import annotations

import math
from typing import List, Optional

import torch
from torch import nn

from .config import CostNetConfig


class BasicBlock(nn.Module):
    """torchvision's ResNet BasicBlock (two 3x3 convolutions, identity or 1x1 downsample)."""

    def __init__(self, inplanes: int, planes: int, stride: int) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, planes, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.relu = nn.ReLU(inplace=True)
        self.conv2 = nn.Conv2d(planes, planes, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.downsample: Optional[nn.Sequential] = None
        if stride != 1 or inplanes != planes:
            self.downsample = nn.Sequential(nn.Conv2d(inplanes, planes, 1, stride, bias=False),
                                            nn.BatchNorm2d(planes))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        identity = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.bn2(self.conv2(out))
        return self.relu(out + identity)


class ResNet18Trunk(nn.Module):
    """torchvision ResNet18 without its fc layer; the first convolution takes `in_channels`."""

    def __init__(self, in_channels: int, width: int) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(in_channels, width, 7, 2, 3, bias=False)
        self.bn1 = nn.BatchNorm2d(width)
        self.relu = nn.ReLU(inplace=True)
        self.maxpool = nn.MaxPool2d(3, 2, 1)
        w = width
        self.layer1 = nn.Sequential(BasicBlock(w, w, 1), BasicBlock(w, w, 1))
        self.layer2 = nn.Sequential(BasicBlock(w, 2 * w, 2), BasicBlock(2 * w, 2 * w, 1))
        self.layer3 = nn.Sequential(BasicBlock(2 * w, 4 * w, 2), BasicBlock(4 * w, 4 * w, 1))
        self.layer4 = nn.Sequential(BasicBlock(4 * w, 8 * w, 2), BasicBlock(8 * w, 8 * w, 1))
        self.avgpool = nn.AdaptiveAvgPool2d((1, 1))

    def stages(self, x: torch.Tensor) -> List[torch.Tensor]:
        """Outputs after stem (conv1+bn1+relu), maxpool, layer1..4 and the pooled features."""
        out = []
        x = self.relu(self.bn1(self.conv1(x)))
        out.append(x)
        x = self.maxpool(x)
        out.append(x)
        for layer in (self.layer1, self.layer2, self.layer3, self.layer4):
            x = layer(x)
            out.append(x)
        out.append(torch.flatten(self.avgpool(x), 1))
        return out

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.stages(x)[-1]


class CostNet(nn.Module):
    """Traversability in [0, 1] of the last patch of each sequence, given the robot's velocity."""

    def __init__(self, config: Optional[CostNetConfig] = None) -> None:
        super().__init__()
        cfg = config or CostNetConfig()
        cfg.validate()
        self.config = cfg
        self.register_buffer("input_mean", torch.tensor(cfg.input_mean).view(1, -1, 1, 1))
        self.register_buffer("input_std", torch.tensor(cfg.input_std).view(1, -1, 1, 1))
        # The random frequency matrix is part of the model (saved with the weights).
        self.register_buffer("fourier_b", torch.randn(cfg.fourier_m) * cfg.fourier_sigma)
        self.register_buffer("velocity_scale", torch.tensor(cfg.velocity_scale))
        self.trunk = ResNet18Trunk(cfg.in_channels, cfg.trunk_width)
        layers: List[nn.Module] = []
        width = cfg.fourier_dim
        for w in cfg.mlp_widths:
            layers += [nn.Linear(width, w), nn.ReLU(inplace=True)]
            width = w
        self.velocity_mlp = nn.Sequential(*layers)
        step_dim = cfg.feature_dim + width
        if cfg.use_lstm:
            self.lstm: Optional[nn.LSTM] = nn.LSTM(step_dim, cfg.lstm_hidden, batch_first=True)
            self.head = nn.Linear(cfg.lstm_hidden, 1)
        else:
            self.lstm = None
            self.head = nn.Linear(step_dim, 1)

    # The buffers input_mean/std and velocity_scale duplicate the config; they are not exported
    # (the config is the one source of truth in the file). See export.state_dict_for_export.
    NON_EXPORTED = ("input_mean", "input_std", "velocity_scale")

    def fourier_features(self, velocity: torch.Tensor) -> torch.Tensor:
        """[B, 2] (v [m/s], omega [rad/s]) -> [B, fourier_dim]."""
        vn = velocity / self.velocity_scale.to(velocity.dtype)
        b = self.fourier_b.to(velocity.dtype)
        parts = []
        comps = (0, 1) if self.config.use_omega else (0,)
        for c in comps:
            arg = 2.0 * math.pi * vn[:, c:c + 1] * b[None, :]
            parts += [torch.cos(arg), torch.sin(arg)]
        return torch.cat(parts, dim=1)

    def velocity_features(self, velocity: torch.Tensor) -> torch.Tensor:
        return self.velocity_mlp(self.fourier_features(velocity))

    def patch_features(self, patches: torch.Tensor) -> torch.Tensor:
        """[N, C, P, P] raw patches -> [N, feature_dim] CNN features."""
        return self.trunk((patches - self.input_mean) / self.input_std)

    def sequence_head(self, features: torch.Tensor, velocity: torch.Tensor) -> torch.Tensor:
        """[B, T, feature_dim] CNN features of each step, [B, 2] velocity -> [B] traversability."""
        u = self.velocity_features(velocity)
        x = torch.cat([features, u[:, None, :].expand(-1, features.shape[1], -1)], dim=2)
        if self.lstm is not None:
            h, _ = self.lstm(x)
            last = h[:, -1]
        else:
            last = x[:, -1]
        return torch.sigmoid(self.head(last)).squeeze(1)

    def forward(self, patches: torch.Tensor, velocity: torch.Tensor) -> torch.Tensor:
        """[B, T, C, P, P] patch sequences (oldest first), [B, 2] velocity -> [B] traversability."""
        b, t = patches.shape[:2]
        f = self.patch_features(patches.reshape(b * t, *patches.shape[2:])).reshape(b, t, -1)
        return self.sequence_head(f, velocity)

    def forward_indexed(self, patches: torch.Tensor, sequences: torch.Tensor,
                        velocity: torch.Tensor) -> torch.Tensor:
        """What the costmap does: [N, C, P, P] patches, CNN once per patch; [B, T] indices into them
        (oldest first); one velocity [2] for the frame -> [B] traversability."""
        f = self.patch_features(patches)
        seq_f = f[sequences.long()]
        return self.sequence_head(seq_f, velocity.reshape(1, 2).expand(sequences.shape[0], 2))


def randomize_batchnorm(model: nn.Module, generator: torch.Generator) -> None:
    """Gives every BatchNorm non-trivial statistics and affine parameters, so folding is tested.
    Variances are chosen so activations stay O(1) through the trunk."""
    for m in model.modules():
        if isinstance(m, nn.BatchNorm2d):
            n = m.num_features
            with torch.no_grad():
                m.weight.copy_(0.5 + 0.5 * torch.rand(n, generator=generator))
                m.bias.copy_(0.2 * torch.randn(n, generator=generator))
                m.running_mean.copy_(0.2 * torch.randn(n, generator=generator))
                m.running_var.copy_(0.5 + torch.rand(n, generator=generator))
