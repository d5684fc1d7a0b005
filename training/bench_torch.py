#!/usr/bin/env python3
"""PyTorch anchor of `trav_bench inference` (CostNet, default) and `trav_bench segmentation`
(`--model fastscnn`): the same network on the same work.

Fast-SCNN: one --width x --height RGB image to a label image (forward, bilinear upsampling of the
logits, argmax), random default-config weights unless --weights; prints the fields of
`trav_bench segmentation` (ms_per_image, ...).

CostNet:

CNN once per patch, then the T-step sequences (the T patches on the line from the grid centre to
each patch) through the LSTM, exactly as the C++ engine does, in eval mode under torch.no_grad. The
best CPU setting is picked by timing the variants (plain, channels-last, torch.jit.freeze,
torch.jit.optimize_for_inference) unless --variant says which. Prints one JSON line with the fields
of `trav_bench inference` (patches, threads, ms_per_frame, gflops with the same useful-FLOP count).

  /usr/bin/python3 training/bench_torch.py --patches 2116 --threads 2
  /usr/bin/python3 training/bench_torch.py --model fastscnn --threads 2
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import load  # noqa: E402
from trav_costmap.model import CostNet, randomize_batchnorm  # noqa: E402

VARIANTS = ("plain", "channels_last", "freeze", "freeze_channels_last", "optimize_for_inference")


def frame_inputs(cfg: CostNetConfig, patches: int, seq_len: int, seed: int) -> Tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Random patches in physical ranges and the line-of-sight sequences of trav_bench inference."""
    rng = np.random.default_rng(seed)
    p = cfg.patch_size
    known = rng.random((patches, 1, p, p)) > 0.2
    x = rng.random((patches, cfg.in_channels, p, p)).astype(np.float32)
    scale = np.array([1, 1, 1, 45, 0.05, 0.15][: cfg.in_channels - 1] + [0] * max(0, cfg.in_channels - 7), np.float32)
    x[:, : cfg.in_channels - 1] *= scale[:, None, None] * known
    x[:, cfg.in_channels - 1] = known[:, 0]
    side = math.ceil(math.sqrt(patches))
    c = (side - 1) / 2.0
    seq = np.zeros((patches, seq_len), np.int32)
    for i in range(patches):
        py, px = divmod(i, side)
        dy, dx = py - c, px - c
        n = max(1e-9, math.hypot(dx, dy))
        for t in range(seq_len):
            back = seq_len - 1 - t
            qy = min(max(int(np.floor(py - back * dy / n + 0.5)), 0), side - 1)
            qx = min(max(int(np.floor(px - back * dx / n + 0.5)), 0), side - 1)
            seq[i, t] = min(qy * side + qx, patches - 1)
    return torch.from_numpy(x), torch.from_numpy(seq).long(), torch.tensor([0.6, 0.3])


def useful_flops(cfg: CostNetConfig, patches: int, outputs: int, seq_len: int) -> float:
    """FLOPs of the work that matters (multiply-adds on kernel taps inside the map count 2), the
    same count as CostNet::flops in C++."""
    def conv(cin: int, cout: int, k: int, s: int, pad: int, h: int) -> Tuple[float, int]:
        out = (h + 2 * pad - k) // s + 1
        taps1d = [sum(1 for ky in range(k) if 0 <= o * s - pad + ky < h) for o in range(out)]
        return float(sum(a * b for a in taps1d for b in taps1d)) * cin * cout, out
    w, h = cfg.trunk_width, cfg.patch_size
    macs, h = conv(cfg.in_channels, w, 7, 2, 3, h)
    h = (h + 2 - 3) // 2 + 1
    cin = w
    for layer in range(4):
        cout = w << layer
        for b in range(2):
            s = 2 if layer > 0 and b == 0 else 1
            m1, h1 = conv(cin, cout, 3, s, 1, h)
            m2, _ = conv(cout, cout, 3, 1, 1, h1)
            macs += m1 + m2
            if s != 1 or cin != cout:
                macs += conv(cin, cout, 1, s, 0, h)[0]
            cin, h = cout, h1
    hd = cfg.lstm_hidden
    macs += (4 * hd if cfg.use_lstm else 1) * cfg.feature_dim
    total = 2.0 * macs * patches
    if cfg.use_lstm:
        total += outputs * (2.0 * 4 * hd * hd * max(0, seq_len - 1) + 2.0 * hd)
    return total


class Indexed(torch.nn.Module):
    """forward_indexed as a module (for tracing)."""

    def __init__(self, model: CostNet, channels_last: bool) -> None:
        super().__init__()
        self.model = model
        self.channels_last = channels_last

    def forward(self, patches: torch.Tensor, seq: torch.Tensor, vel: torch.Tensor) -> torch.Tensor:
        if self.channels_last:
            patches = patches.contiguous(memory_format=torch.channels_last)
        return self.model.forward_indexed(patches, seq, vel)


def build(wrap: Callable[[bool], torch.nn.Module], variant: str,
          inputs: Tuple[torch.Tensor, ...]) -> Callable[..., torch.Tensor]:
    """The module `wrap(channels_last)` prepared as `variant` (plain, channels-last, traced and frozen...)."""
    cl = "channels_last" in variant
    m = wrap(cl)
    if cl:
        m = m.to(memory_format=torch.channels_last)
    m.eval()
    if variant.startswith("freeze") or variant == "optimize_for_inference":
        traced = torch.jit.trace(m, inputs)
        return torch.jit.optimize_for_inference(traced) if variant == "optimize_for_inference" else torch.jit.freeze(traced)
    return m


def best_variant(wrap: Callable[[bool], torch.nn.Module], variant: str, inputs: Tuple[torch.Tensor, ...],
                 repeats: int) -> Dict[str, object]:
    """Builds the variants (all for "auto"), times each briefly, then times the fastest: median and
    minimum wall time [ms], CPU time of all threads per call (shows waiting on a shared machine), and
    the variants that failed (e.g. MKL-DNN's adaptive pooling needs divisible sizes)."""
    variants = VARIANTS if variant == "auto" else (variant,)
    trials: Dict[str, float] = {}
    failed: Dict[str, str] = {}
    with torch.no_grad():
        fns = {v: build(wrap, v, inputs) for v in variants}
        if len(variants) > 1:
            for v in variants:
                try:
                    trials[v] = round(time_ms(fns[v], inputs, 2), 1)
                except RuntimeError as e:
                    failed[v] = str(e).strip().splitlines()[-1][:120]
        best = min(trials, key=trials.get) if trials else variants[0]
        cpu0 = time.process_time()
        ms, ms_min = time_stats(fns[best], inputs, repeats)
        cpu_ms = (time.process_time() - cpu0) * 1e3 / (repeats + 2)
    return {"fn": fns[best], "variant": best, "trials": trials, "failed": failed, "ms": ms, "ms_min": ms_min,
            "cpu_ms": cpu_ms}


def time_ms(fn: Callable[..., torch.Tensor], inputs: Tuple[torch.Tensor, ...], repeats: int) -> float:
    return time_stats(fn, inputs, repeats)[0]


def time_stats(fn: Callable[..., torch.Tensor], inputs: Tuple[torch.Tensor, ...], repeats: int) -> Tuple[float, float]:
    """(median, minimum) wall time of one call [ms]."""
    with torch.no_grad():
        fn(*inputs)
        fn(*inputs)  # warm-up (profiling executor needs two runs)
        t = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn(*inputs)
            t.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(t), min(t)


class Labels(torch.nn.Module):
    """Fast-SCNN image -> labels (what the segmentation node needs), as one module for tracing."""

    def __init__(self, model: torch.nn.Module, channels_last: bool) -> None:
        super().__init__()
        self.model = model
        self.channels_last = channels_last

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        return self.model(x).argmax(1)


def fastscnn_flops(model: torch.nn.Module, width: int, height: int) -> float:
    """Multiply-adds x 2 of the convolutions (the count of FastScnn::flops in C++), by hooks."""
    total = [0.0]

    def hook(m: torch.nn.Conv2d, _inp: Tuple[torch.Tensor, ...], out: torch.Tensor) -> None:
        total[0] += 2.0 * out.numel() * (m.in_channels // m.groups) * m.kernel_size[0] * m.kernel_size[1]
    handles = [m.register_forward_hook(hook) for m in model.modules() if isinstance(m, torch.nn.Conv2d)]
    with torch.no_grad():
        model(torch.zeros(1, 3, height, width))
    for h in handles:
        h.remove()
    return total[0]


def bench_fastscnn(a: argparse.Namespace) -> int:
    from trav_costmap.fastscnn import FastSCNN, FastScnnConfig, load as load_fastscnn
    shipped = Path(__file__).resolve().parent.parent / "weights" / "fastscnn.safetensors"
    weights = a.weights or (str(shipped) if shipped.exists() and not a.random else None)
    if weights:
        model = load_fastscnn(weights)
    else:
        # He init and non-trivial batch norms, as nn::synthetic::randomFastScnnWeights in C++ (PyTorch's default
        # init shrinks the activations into denormals, which would time something else).
        model = FastSCNN(FastScnnConfig())
        for m in model.modules():
            if isinstance(m, torch.nn.Conv2d):
                torch.nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
        randomize_batchnorm(model, torch.Generator().manual_seed(a.seed))
    model.eval()
    g = torch.Generator().manual_seed(a.seed)
    x = (torch.rand(1, 3, a.height, a.width, generator=g) * 255).round() / 255
    inputs = (x,)
    r = best_variant(lambda cl: Labels(model, cl), a.variant, inputs, a.repeats)
    ms, ms_min, cpu_ms = r["ms"], r["ms_min"], r["cpu_ms"]
    flops = fastscnn_flops(model, a.width, a.height)
    print(json.dumps({"benchmark": "segmentation", "engine": "pytorch", "torch": torch.__version__, "width": a.width,
                      "height": a.height, "threads": torch.get_num_threads(), "repeats": a.repeats,
                      "ms_per_image": round(ms, 3), "ms_min": round(ms_min, 3), "cpu_ms_per_image": round(cpu_ms, 3),
                      "hz": round(1e3 / ms, 2), "gflops": round(flops / (ms * 1e6), 2),
                      "gflop_per_image": round(flops * 1e-9, 3), "variant": r["variant"], "variant_trials_ms": r["trials"],
                      "variants_failed": r["failed"], "weights": weights or "random"}))
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", choices=("costnet", "fastscnn"), default="costnet")
    p.add_argument("--width", type=int, default=640, help="fastscnn: image width [px]")
    p.add_argument("--height", type=int, default=480, help="fastscnn: image height [px]")
    p.add_argument("--patches", type=int, default=2116)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--seq-len", type=int, default=None, help="default: the config's seq_len")
    p.add_argument("--weights", default=None, help="a weights file (default: costnet: a random default-config "
                   "model; fastscnn: weights/fastscnn.safetensors when it exists, else random)")
    p.add_argument("--random", action="store_true", help="fastscnn: random weights even when the shipped ones exist")
    p.add_argument("--variant", choices=("auto",) + VARIANTS, default="auto")
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args(argv)
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    if a.model == "fastscnn":
        return bench_fastscnn(a)
    if a.weights:
        model = load(a.weights)
    else:
        model = CostNet(CostNetConfig())
        randomize_batchnorm(model, torch.Generator().manual_seed(a.seed))
    model.eval()
    cfg = model.config
    seq_len = a.seq_len or cfg.seq_len
    inputs = frame_inputs(cfg, a.patches, seq_len, a.seed)
    r = best_variant(lambda cl: Indexed(model, cl), a.variant, inputs, a.repeats)
    ms, ms_min, cpu_ms, best, trials = r["ms"], r["ms_min"], r["cpu_ms"], r["variant"], r["trials"]
    with torch.no_grad():
        mean_t = float(r["fn"](*inputs).mean())
    flops = useful_flops(cfg, a.patches, a.patches, seq_len)
    print(json.dumps({"benchmark": "inference", "engine": "pytorch", "torch": torch.__version__, "patches": a.patches,
                      "outputs": a.patches, "seq_len": seq_len, "threads": torch.get_num_threads(), "repeats": a.repeats,
                      "ms_per_frame": round(ms, 3), "ms_min": round(ms_min, 3), "cpu_ms_per_frame": round(cpu_ms, 3), "gflops": round(flops / (ms * 1e6), 2),
                      "gflop_per_frame": round(flops * 1e-9, 3), "variant": best, "variant_trials_ms": trials,
                      "mean_traversability": round(mean_t, 4)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
