"""The output calibration of CostNet (include/trav_costmap/costmap/output_calibration.hpp): a
monotone piecewise-linear map from the network's output to t = P(label >= threshold), fitted by
isotonic regression, and the reliability numbers that show whether a t means what it says."""
from __future__ import annotations

import json
from typing import Dict, List, Sequence, Tuple

import numpy as np

# The label level below which a moment counts as high risk. 0.25 is the simulator's own line for
# each of the label's terms: a traction margin of 0.25 is a ground speed of a quarter of the
# command, the progress criterion of the measured climbing limits (trav_sim --climb); a rollover
# margin of 0.26 is the 45 deg tilt at which the simulator counts a rollover; an alpha below 0.25 is
# a jolt beyond 1.15 sigma of the ride at cruise speed (launch_docs/method.md, "Calibration").
DEFAULT_THRESHOLD = 0.25


def pool_adjacent_violators(y: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The non-decreasing sequence closest to y in weighted least squares (isotonic regression)."""
    values: List[float] = []
    weights: List[float] = []
    counts: List[int] = []
    for yi, wi in zip(y.astype(float), w.astype(float)):
        values.append(yi)
        weights.append(wi)
        counts.append(1)
        while len(values) > 1 and values[-2] > values[-1]:
            wsum = weights[-2] + weights[-1]
            merged = (values[-2] * weights[-2] + values[-1] * weights[-1]) / wsum
            n = counts[-2] + counts[-1]
            del values[-1], weights[-1], counts[-1]
            values[-1], weights[-1], counts[-1] = merged, wsum, n
    return np.repeat(np.array(values), counts)


def fit(raw: np.ndarray, event: np.ndarray, bins: int = 40) -> Tuple[List[float], List[float]]:
    """Knots (x, y) of the map raw -> P(event): the outputs in `bins` quantile bins, each bin's mean
    output against its event frequency, made non-decreasing by pool_adjacent_violators (weighted
    by the bins' sizes). Bins with equal mean output are merged, so x strictly increases."""
    raw = np.asarray(raw, dtype=float)
    event = np.asarray(event, dtype=float)
    if raw.shape != event.shape or raw.size < 2 * bins:
        raise ValueError(f"calibration: {raw.size} outputs for {event.size} events, need at least {2 * bins}")
    order = np.argsort(raw, kind="stable")
    groups = np.array_split(order, bins)
    x = np.array([raw[g].mean() for g in groups])
    f = np.array([event[g].mean() for g in groups])
    n = np.array([len(g) for g in groups], dtype=float)
    keep_x, keep_f, keep_n = [x[0]], [f[0]], [n[0]]
    for xi, fi, ni in zip(x[1:], f[1:], n[1:]):
        if xi <= keep_x[-1] + 1e-7:  # the same output: one knot
            keep_f[-1] = (keep_f[-1] * keep_n[-1] + fi * ni) / (keep_n[-1] + ni)
            keep_n[-1] += ni
        else:
            keep_x.append(xi), keep_f.append(fi), keep_n.append(ni)
    y = pool_adjacent_violators(np.array(keep_f), np.array(keep_n))
    return [float(v) for v in keep_x], [float(np.clip(v, 0.0, 1.0)) for v in y]


def apply(x: Sequence[float], y: Sequence[float], raw: np.ndarray) -> np.ndarray:
    """The map as the C++ engine applies it: linear between the knots, the end values beyond."""
    return np.interp(np.asarray(raw, dtype=float), np.asarray(x), np.asarray(y))


def reliability(t: np.ndarray, event: np.ndarray, bins: int = 10) -> Dict[str, object]:
    """Per bin of t (equal widths over [0, 1]): count, mean t, event frequency; and the expected
    calibration error (the count-weighted mean |mean t - frequency|)."""
    t = np.asarray(t, dtype=float)
    event = np.asarray(event, dtype=float)
    edges = np.linspace(0.0, 1.0, bins + 1)
    which = np.clip(np.digitize(t, edges[1:-1]), 0, bins - 1)
    rows, ece = [], 0.0
    for b in range(bins):
        m = which == b
        if not m.any():
            continue
        mean_t, freq = float(t[m].mean()), float(event[m].mean())
        rows.append({"bin": [float(edges[b]), float(edges[b + 1])], "count": int(m.sum()), "mean_t": mean_t,
                     "frequency": freq})
        ece += m.sum() * abs(mean_t - freq)
    return {"bins": rows, "ece": float(ece / max(1, t.size)), "samples": int(t.size)}


def metadata_json(x: Sequence[float], y: Sequence[float], threshold: float, fitted_on: str, sequences: int) -> str:
    """The weights file's __metadata__["calibration"] (OutputCalibration::fromJson reads it)."""
    return json.dumps({"threshold": threshold, "x": list(x), "y": list(y), "fitted_on": fitted_on,
                       "sequences": sequences, "method": "isotonic regression over quantile bins",
                       "meaning": f"t = P(label >= {threshold}): a drive over the cell at this speed "
                                  "stays clear of a high-risk moment (jolt, tilt near rollover, loss of traction)"})
