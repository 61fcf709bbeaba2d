"""Bifurcation and hysteresis from continuation rows: transition values, coexistence range,
and the figure of stride length, period and speed against the parameter (paper Fig. 11).

Rows arrive typed (``scenarios.results``): numbers as floats or None, ``stride_lengths`` a
list of floats, ``gait`` a string or None."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from entrain.recording.files import save_figure

from .figures import axis_label
from .summaries import Block, figure


def _f(x):
    """A finite number, or None."""
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) else None


def _going(records, pname, direction) -> str:
    """"going up" or "going down": which way the parameter actually moved on that pass (the
    second pass of u0 5.5 → 8.2 → 3.0 goes down; a grid can also start downward, as when
    continuing a wavelength down from 4.45 m). A pass of one value keeps its pass name."""
    xs = [_f(r[pname]) for r in records if r["direction"] == direction]
    xs = [x for x in xs if x is not None]
    if len(xs) > 1 and xs[-1] != xs[0]:
        return "going down" if xs[-1] < xs[0] else "going up"
    return "going up" if direction == "up" else "going down"


@dataclass
class Transitions(Block):
    """Where a continuation's gait changes, going up and coming down (the paper's hysteresis): the
    values of the continued ``parameter`` (u0 in the paper) and the per-value figures."""
    parameter: str = figure("the parameter continued (its name in the rows)", default="", row=False, required=True)
    walk_to_run: float | None = figure("first value going up at which the gait is a run", row=False)
    run_to_walk: float | None = figure("first value going down at which it walks again", row=False)
    walk_min: float | None = figure("lowest value at which walking survived", row=False)
    run_max: float | None = figure("highest value at which running survived", row=False)
    coexistence: list[float] | None = figure("[lo, hi] where the up branch walks and the down branch runs", row=False)
    survived: list[float] | None = figure("[lo, hi] of the values at which a gait survived", row=False)
    fell_at: list[float] = figure("the values whose hold fell or diverged", default=[], row=False)
    fell_up: list[float] = figure("those going up", default=[], row=False)
    fell_down: list[float] = figure("those going down", default=[], row=False)
    restarted: list[list[Any]] = figure("[value, the value whose standing state it started again from, pass] "
                                        "for each hold after a fall", default=[], row=False)
    per_value: list[dict[str, Any]] = figure("per hold: the value, pass, gait, period, speed, stride length and "
                                             "period, fell", default=[], row=False)


def headline(records, pname: str) -> Transitions:
    """The transitions of continuation rows over parameter ``pname`` (see ``Transitions``): the
    continuation goes on past a fall by starting the next hold from a standing state of an
    earlier value, so each pass lists the values that fell and those that started again."""
    up = [r for r in records if r["direction"] == "up" and r["status"] == "ok"]
    down = [r for r in records if r["direction"] == "down" and r["status"] == "ok"]
    w2r = next((_f(r[pname]) for r in up if r["gait"] == "run"), None)
    was_running = False
    r2w = None
    for r in down:
        if r["gait"] == "run":
            was_running = True
        elif r["gait"] == "walk" and was_running:
            r2w = _f(r[pname])
            break
    walks = [_f(r[pname]) for r in up + down if r["gait"] == "walk"]
    runs = [_f(r[pname]) for r in up + down if r["gait"] == "run"]
    up_walk = {_f(r[pname]) for r in up if r["gait"] == "walk"}
    down_run = {_f(r[pname]) for r in down if r["gait"] == "run"}
    both = sorted(up_walk & down_run)
    fell = {d: [_f(r[pname]) for r in records if r["direction"] == d and r["status"] in ("fell", "diverged")]
            for d in ("up", "down")}
    return Transitions(
        parameter=pname, walk_to_run=w2r, run_to_walk=r2w,
        walk_min=min(walks) if walks else None, run_max=max(runs) if runs else None,
        coexistence=[both[0], both[-1]] if both else None,
        survived=[min(walks + runs), max(walks + runs)] if walks + runs else None,
        fell_at=[_f(r[pname]) for r in records if r["status"] in ("fell", "diverged")],
        fell_up=fell["up"], fell_down=fell["down"],
        restarted=[[_f(r[pname]), _f(r.get("restarted_from")), r["direction"]] for r in records
                   if _f(r.get("restarted_from")) is not None],
        per_value=[{pname: _f(r[pname]), "direction": r["direction"], "gait": r["gait"] or None,
                    "period": _f(r.get("period")),
                    "speed": _f(r["speed"]), "stride_length": _f(r["stride_length"]),
                    "stride_period": _f(r["stride_period"]), "fell": r["status"] != "ok"} for r in records])


def hysteresis_plot(records, pname, path, title=""):
    """Stride length, stride period and speed against the parameter, both directions."""
    fig = Figure(figsize=(7, 9))
    axes = fig.subplots(3, 1, sharex=True)
    first, back = _going(records, pname, "up"), _going(records, pname, "down")
    style = {("down", "walk"): dict(marker="o", color="#285ad2", mfc="white", ms=8, label=f"walk, {back}"),
             ("down", "run"): dict(marker="^", color="#d23c28", mfc="white", ms=8, label=f"run, {back}"),
             ("up", "walk"): dict(marker="o", color="#285ad2", mfc="#285ad2", ms=4, label=f"walk, {first}"),
             ("up", "run"): dict(marker="^", color="#d23c28", mfc="#d23c28", ms=4, label=f"run, {first}")}
    for key, st in style.items():
        sel = [r for r in records if r["direction"] == key[0] and r["gait"] == key[1] and r["status"] == "ok"]
        if not sel:
            continue
        x = np.array([r[pname] for r in sel], dtype=float)
        for ax, col in zip(axes, ("stride_length", "stride_period", "speed")):
            ax.plot(x, np.array([r[col] for r in sel], dtype=float), ls="none", **st)
    fell = _mark_falls(axes, records, pname)
    for ax, label in zip(axes, ("stride length (m)", "stride period (s)", "speed (m/s)")):
        ax.set_ylabel(label)
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=8)
    axes[-1].set_xlabel(axis_label(pname) + ("  (dotted, ×: the hold fell)" if fell else ""))
    fig.suptitle(title or f"gait against {pname}")
    return save_figure(fig, path)


def _mark_falls(axes, records, pname) -> list:
    """A dotted line at each value whose hold fell, and a cross on the axis' floor for each
    pass that fell there (filled: going up, open: going down), in the legend of the first."""
    fell = []
    for direction, st in (("up", dict(color="k", marker="x", ms=8)), ("down", dict(color="#d23c28", marker="x", ms=11,
                                                                                   mew=2))):
        xs = [r[pname] for r in records if r["direction"] == direction and r["status"] in ("fell", "diverged")]
        fell += xs
        for k, ax in enumerate(axes):
            for x in xs:
                ax.axvline(x, color=st["color"], lw=0.6, ls=":")
            if xs:
                ax.plot(xs, [0.02] * len(xs), ls="none", transform=ax.get_xaxis_transform(), clip_on=False,
                        label=f"fell, {_going(records, pname, direction)}" if k == 0 else None, **st)
    return fell


def bifurcation_diagram(records, pname, path, title=""):
    """Every stride length of each held value's analysis window against the parameter: one
    dot per value for a period-1 gait, k for period-k, a smear for quasi-periodic or chaotic."""
    fig = Figure(figsize=(8, 5))
    ax = fig.subplots()
    for direction, style in (("down", dict(mfc="white", color="#d23c28", label=_going(records, pname, "down"))),
                             ("up", dict(color="#285ad2", label=_going(records, pname, "up")))):
        xs, ys = [], []
        for r in records:
            if r["direction"] != direction or r["status"] != "ok" or not r.get("stride_lengths"):
                continue
            vals = list(r["stride_lengths"])
            xs += [r[pname]] * len(vals)
            ys += vals
        if xs:
            ax.plot(xs, ys, "o", ms=3, ls="none", **style)
    fell = _mark_falls([ax], records, pname)
    ax.set_xlabel(axis_label(pname) + ("  (dotted, ×: the hold fell)" if fell else ""))
    ax.set_ylabel("stride length (m)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set_title(title or f"stride length against {pname}")
    return save_figure(fig, path)
