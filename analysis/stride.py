"""Stride-time dynamics, as a gait lab measures them: the intervals between successive
touchdowns of one foot, their mean, SD and coefficient of variation, and the long-range
correlations of their fluctuations by detrended fluctuation analysis (DFA).

DFA (Peng et al. 1995, as applied to stride intervals by Hausdorff et al. 1995): the series'
profile y(k) = Σ (x_i − mean) is cut into boxes of n intervals (from both ends, so that no
interval is left out); a straight line is fitted in each box and F(n) is the RMS of the
residuals. α is the slope of log F(n) against log n over box sizes from ``DFA_MIN_BOX`` to a
quarter of the series: 0.5 for uncorrelated fluctuations, 1.0 for 1/f noise, 1.5 for Brownian
motion. Healthy adults' stride intervals give α ≈ 0.75–1.0 (young adults 0.87 ± 0.15, Hausdorff
et al., J Appl Physiol 1996; 80:1448), a CV of 1–3 %.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import gait
from .summaries import Block, figure

DFA_MIN_BOX = 4
DFA_MIN_SERIES = 64  # fewer intervals give α from too few boxes of the largest sizes


def stride_intervals(tr, foot: int = 0, t_from: float = 0.0, t_to: float = math.inf) -> np.ndarray:
    """Stride times (s) of the strides of one foot that start in [t_from, t_to)."""
    s = gait.strides(tr, foot)
    s = s[(s[:, 0] >= t_from) & (s[:, 0] < t_to)]
    return s[:, 1].copy()


def dfa(x, scales=None) -> tuple[float, np.ndarray, np.ndarray]:
    """(α, box sizes, F) of the series x by first-order DFA (see the module's note). Box sizes
    default to ~12 log-spaced integers from DFA_MIN_BOX to len(x) // 4."""
    x = np.asarray(x, dtype=float)
    if len(x) < DFA_MIN_SERIES:
        raise ValueError(f"DFA needs at least {DFA_MIN_SERIES} intervals, got {len(x)}")
    if not np.all(np.isfinite(x)):
        raise ValueError("DFA needs finite values")
    y = np.cumsum(x - x.mean())
    if scales is None:
        scales = np.unique(np.round(np.geomspace(DFA_MIN_BOX, len(x) // 4, 12)).astype(int))
    scales = np.asarray(scales, dtype=int)
    F = np.empty(len(scales))
    for j, n in enumerate(scales):
        m = len(y) // n
        boxes = np.concatenate([y[:m * n].reshape(m, n), y[len(y) - m * n:].reshape(m, n)])
        k = np.arange(n, dtype=float)
        kc = k - k.mean()
        slope = (boxes - boxes.mean(axis=1, keepdims=True)) @ kc / (kc @ kc)
        resid = boxes - boxes.mean(axis=1, keepdims=True) - slope[:, None] * kc[None, :]
        F[j] = math.sqrt(float(np.mean(resid * resid)))
    ok = F > 0
    if ok.sum() < 2:
        return math.nan, scales, F
    alpha = float(np.polyfit(np.log(scales[ok]), np.log(F[ok]), 1)[0])
    return alpha, scales, F


@dataclass
class StrideDynamics(Block):
    """Stride-to-stride variability as human gait studies report it (``stride_dynamics``)."""
    n_strides: int = figure("stride intervals in the window", row=False, default=0)
    stride_time_mean: float | None = figure("mean stride time", "s", row=False)
    stride_time_sd: float | None = figure("standard deviation of the stride time", "s", row=False)
    stride_time_cv: float | None = figure("coefficient of variation of the stride time (SD / mean)")
    dfa_alpha: float | None = figure(f"detrended fluctuation exponent α of the stride times (from "
                                     f"{DFA_MIN_SERIES} strides)")


def stride_dynamics(tr, t_from: float = 0.0, t_to: float = math.inf, foot: int = 0) -> StrideDynamics:
    """Number of strides, mean, SD and CV of the stride time, and DFA α (None below
    DFA_MIN_SERIES strides)."""
    x = stride_intervals(tr, foot, t_from, t_to)
    if len(x) < 2:
        return StrideDynamics(n_strides=len(x))
    mean, sd = float(x.mean()), float(x.std(ddof=1))
    return StrideDynamics(n_strides=int(len(x)), stride_time_mean=mean, stride_time_sd=sd, stride_time_cv=sd / mean,
                          dfa_alpha=dfa(x)[0] if len(x) >= DFA_MIN_SERIES else None)
