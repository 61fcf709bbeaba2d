"""Recovery from a push: how many steps until the gait is back on its limit cycle."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import gait
from .summaries import Block, figure

RECOVERY_TOL = 0.05  # every later step within 5% of the steady step length and time


@dataclass
class Recovery(Block):
    """How a walker came back from a push (``recovery``)."""
    push_onset: float | None = figure("the push's start (a gait-started push: its event's time plus delay)", "s")
    recovered: bool = figure(f"every step from some step on within {RECOVERY_TOL:.0%} of the steady step's "
                             "length and time", required=True, default=False)
    steps_to_recover: int | None = figure("steps after the push until that sequence begins (0: none left the band)")
    recovery_time: float | None = figure("from the push to the touchdown that begins it", "s")
    max_step_deviation: float | None = figure("largest relative change of step length after the push")
    steps_after: list[float | None] = figure("step lengths after the push relative to the steady one (a sweep row "
                                      "keeps the first 15)", default=[])


def recovery(tr, push_start: float, tol: float = RECOVERY_TOL, n_ref: int = 6) -> Recovery:
    """Steps after a push until every later step is within ``tol`` of the steady step (the mean
    of the ``n_ref`` steps before the push) in both length and time.

    ``push_start`` inf: the push never came (its gait event did not occur). A fall gives
    recovered False and None figures."""
    out = Recovery(push_onset=push_start if math.isfinite(push_start) else None)
    st = gait.steps(tr)
    before = st[st[:, 0] <= push_start]
    after = st[st[:, 0] > push_start]
    if len(before) < n_ref or len(after) < 3:
        return out
    L0, T0 = before[-n_ref:, 3].mean(), before[-n_ref:, 2].mean()
    dev_L = after[:, 3] / L0 - 1.0
    dev_T = after[:, 2] / T0 - 1.0
    out.max_step_deviation = float(np.abs(dev_L).max())
    out.steps_after = [float(v) for v in after[:, 3] / L0]
    if tr.status != "ok":
        return out
    ok = (np.abs(dev_L) <= tol) & (np.abs(dev_T) <= tol)
    # the first index from which every step is within the band (the last two must be)
    k = len(ok)
    while k > 0 and ok[k - 1]:
        k -= 1
    if k >= len(ok) - 2:
        return out
    out.recovered = True
    out.steps_to_recover = int(k)
    t_back = after[k - 1, 0] if k > 0 else push_start
    out.recovery_time = float(t_back - push_start)
    return out

