"""The figure of a finished independent sweep, one class each, listed in ``SWEEP_FIGURES``.

A sweep figure is a class with ``name`` (the file it writes), ``applies(result)`` and
``draw(result, folder)`` → the file name, or None when there was nothing to draw. The first
entry of ``SWEEP_FIGURES`` that applies to a sweep draws its figure, and ``summary.json``
names it under ``figure``. A new sweep figure is one class here and an entry in
``SWEEP_FIGURES``, placed before the entries that would otherwise claim its sweeps.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from entrain.analysis import figures

# a cohort's figures, in this order: the first four the rows have (a walker's own keys for the
# first walker)
COHORT_KEYS = ("sync.percent_synchronized", "floor.percent_synchronized", "stride_time_cv", "dfa_alpha",
               "sync.mean_bout_steps", "floor.mean_bout_steps", "speed")


@dataclass(frozen=True)
class SweepResult:
    """What a finished sweep hands its figure: its name, the axes' columns, the rows' header,
    the rows (records), the cohort axis (an index into columns, or None) and, for a cohort, its
    summaries per combination of the other axes (``sweep.cohort_summaries``)."""

    name: str
    columns: list
    header: list
    records: list
    cohort_axis: int | None = None
    groups: list = ()

    @property
    def ok(self) -> list:
        """The rows that ran (an error row has no figures)."""
        return [r for r in self.records if not r.get("error")]

    @property
    def others(self) -> list:
        """The axes besides the cohort's."""
        return [c for i, c in enumerate(self.columns) if i != self.cohort_axis]

    def cohort_keys(self) -> list:
        """The cohort's figures the rows have: COHORT_KEYS in order, at most four."""
        keys = [c for k in COHORT_KEYS for c in self.header if c == k or c.endswith("." + k) and c.count(".") == 1]
        return list(dict.fromkeys(keys))[:4]


class CohortMap:
    """cohort_map.png: a cohort over two other axes, as a map of the cohort's mean of its first
    figure (percent synchronized on 0–100)."""

    name = "cohort_map.png"

    def applies(self, res: SweepResult) -> bool:
        """A cohort with two other axes or more, whose rows have a cohort figure."""
        return res.cohort_axis is not None and len(res.others) >= 2 and bool(res.cohort_keys())

    def draw(self, res: SweepResult, folder: Path) -> str | None:
        """Draw cohort_map.png over the first two other axes, coloured by each group's cohort mean of
        the first cohort figure (marked fell where no member has it); its file name."""
        (x, y), key = res.others[:2], res.cohort_keys()[0]
        agg = [{x: g[x], y: g[y], key: g["mean"].get(key), "status": "ok" if g["n"].get(key) else "fell"}
               for g in res.groups]
        percent = key.endswith("percent_synchronized")
        figures.outcome_map(agg, x, y, key, folder / self.name, res.name, f"cohort mean of {key}",
                            *((0, 100) if percent else (None, None)))
        return self.name


class CohortProfile:
    """cohort.png: a cohort against its other axis (none: the members alone), each figure the
    rows have one panel, members as dots and the cohort's mean ± SD."""

    name = "cohort.png"

    def applies(self, res: SweepResult) -> bool:
        """A cohort with at most one other axis, whose rows have a cohort figure."""
        return res.cohort_axis is not None and len(res.others) < 2 and bool(res.cohort_keys())

    def draw(self, res: SweepResult, folder: Path) -> str | None:
        """Draw cohort.png from the rows that ran; its file name, or None when nothing was drawn."""
        x = res.others[0] if res.others else res.columns[res.cohort_axis]
        drawn = figures.cohort_profile(res.ok, x, res.cohort_keys(), folder / self.name, res.name,
                                       members_only=not res.others)
        return self.name if drawn else None


# a two-axis map's colour: the first of these columns the rows have (column, label, limits, marks)
MAP_KEYS = (("floor.plv", "PLV of steps with the floor", (0, 1), "floor.locked"),
            ("sync.plv", "phase-locking value", (0, 1), ("sync.in_step", "sync.locked")),
            ("recovery_time", "recovery time (s)", (None, None), None))
MAP_DEFAULT = ("speed", "speed (m/s)", (None, None), None)


class OutcomeMap:
    """map.png: two axes, coloured by the floor's or the pair's phase locking, the recovery time
    or else the speed; a cross where a walker fell."""

    name = "map.png"

    def applies(self, res: SweepResult) -> bool:
        """Two axes, no cohort, and some rows that ran."""
        return res.cohort_axis is None and len(res.columns) == 2 and bool(res.ok)

    def draw(self, res: SweepResult, folder: Path) -> str | None:
        """Draw map.png from the rows that ran, coloured by the first of MAP_KEYS the rows have, else
        the speed; its file name."""
        key, label, lim, mark = next((m for m in MAP_KEYS if m[0] in res.header), MAP_DEFAULT)
        figures.outcome_map(res.ok, res.columns[0], res.columns[1], key, folder / self.name, res.name, label, *lim,
                            mark)
        return self.name


class SurvivalMap:
    """map.png: three axes, the fraction of runs that did not fall over the first two, pooling
    the third (e.g. seeds)."""

    name = "map.png"

    def applies(self, res: SweepResult) -> bool:
        """Three axes, no cohort, and some rows that ran."""
        return res.cohort_axis is None and len(res.columns) == 3 and bool(res.ok)

    def draw(self, res: SweepResult, folder: Path) -> str | None:
        """Draw map.png from the rows that ran; its file name."""
        figures.survival_map(res.ok, *res.columns, folder / self.name, res.name)
        return self.name


@dataclass(frozen=True)
class Profile:
    """A one-axis sweep against its parameter, when the rows have ``column``: ``plot(records,
    x, path, title)`` draws it into ``name``; ``what`` says what it shows."""

    name: str
    column: str
    plot: Callable
    what: str

    def applies(self, res: SweepResult) -> bool:
        """One axis, no cohort, rows that have ``column`` and some rows that ran."""
        return res.cohort_axis is None and len(res.columns) == 1 and self.column in res.header and bool(res.ok)

    def draw(self, res: SweepResult, folder: Path) -> str | None:
        """Draw ``name`` with ``plot`` from the rows that ran, against the axis; its file name."""
        self.plot(res.ok, res.columns[0], folder / self.name, res.name)
        return self.name


# The sweep figures, first match wins: a one-axis sweep of a pair gets its relative phase, a
# classified one its dynamics, a push its recovery, any other its speed.
SWEEP_FIGURES = [CohortMap(), CohortProfile(), OutcomeMap(), SurvivalMap(),
                 Profile("sync_profile.png", "sync.relative_phase_deg", figures.sync_profile,
                         "one axis of a pair: the relative phase and the late |Δx| against it, filled where locked"),
                 Profile("dynamics.png", "lyapunov_per_s", figures.dynamics_profile,
                         "one axis with analysis.dynamics: the Lyapunov exponent and gait class against it"),
                 Profile("recovery.png", "steps_after", figures.recovery_plot,
                         "one axis of pushes: the step lengths after the push, one line per run"),
                 Profile("profile.png", "speed", figures.sweep_profile,
                         "one axis: speed, stride length and period against it, falls marked")]


def sweep_figure(res: SweepResult, folder: Path) -> str | None:
    """Draw the sweep's figure into folder (the first of SWEEP_FIGURES that applies): its file
    name, or None when none applies or there was nothing to draw."""
    fig = next((f for f in SWEEP_FIGURES if f.applies(res)), None)
    return fig.draw(res, Path(folder)) if fig is not None else None
