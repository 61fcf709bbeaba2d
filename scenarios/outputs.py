"""The files a scenario run writes, one class each, listed in ``OUTPUTS``.

An output is a class with ``wanted(scn)`` and ``write(run, folder) -> {key: file name}``; a
new output file is one class here and an entry in ``OUTPUTS`` (``summary.json`` names every
file written under ``files``). Each file is written atomically.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from entrain.analysis import figures, gait, sync
from entrain.recording.files import atomic_write_csv

from .spec import Scenario
from .summary import RunSummary


@dataclass
class Run:
    """What a run produced: the scenario, its summary, (name, Trajectory) per walker, the
    coupled system (its coupling signals) and the floor."""

    scn: Scenario
    summary: RunSummary
    runs: list
    system: object
    terrain: object
    recording: object = None  # a Rerun recording fed while it ran (live viewing), else None


class StridesCsv:
    """strides.csv: every stride of every walker and foot."""

    def wanted(self, scn):
        """Always: every run writes strides.csv."""
        return True

    def write(self, run: Run, folder: Path) -> dict:
        """Write strides.csv: walker, foot, start time (s), period (s), length (m), stance time (s) and
        speed (m/s) of each stride; its key and file name."""
        rows = []
        for name, tr in run.runs:
            for foot in (0, 1):
                for row in gait.strides(tr, foot):
                    rows.append([name, "right" if foot == 0 else "left", *map(float, row)])
        atomic_write_csv(folder / "strides.csv",
                         ["walker", "foot", "start_time", "period", "length", "stance_time", "speed"], rows)
        return {"strides": "strides.csv"}


class PhaseCsv:
    """phase.csv: for each pair of walkers, the relative phase of the second to the first at
    each of the second's right touchdowns within a stride of the first (degrees, 0 =
    in-phase, 180 = anti-phase; see analysis.sync)."""

    def wanted(self, scn):
        """With two walkers or more."""
        return len(scn.walkers) > 1

    def write(self, run: Run, folder: Path) -> dict:
        """Write phase.csv: walker, partner, stride number, time (s) and relative phase (degrees) for
        each pair of walkers; its key and file name."""
        rows = []
        for i, (na, ta) in enumerate(run.runs):
            for nb, tb in run.runs[i + 1:]:
                times, phases = sync.relative_phase(ta, tb)
                rows += [[na, nb, k, float(t), float(p)] for k, (t, p) in enumerate(zip(times, phases))]
        atomic_write_csv(folder / "phase.csv", ["walker", "partner", "stride", "time", "relative_phase_deg"], rows)
        return {"phase": "phase.csv"}


def open_recording(scn: Scenario, path: Path, sinks=()):
    """A Rerun recording of this scenario to ``path`` and ``sinks`` (live viewers), fed by
    ``run.simulate_scenario`` as the run advances."""
    import yaml

    from entrain.recording.rerun import RunRecording  # rerun-sdk: loaded when used

    from .build import build_terrain

    text = yaml.safe_dump(scn.model_dump(mode="json", by_alias=True, exclude_none=True), sort_keys=False)
    return RunRecording(path, scn.name, [w.name for w in scn.walkers], build_terrain(scn),
                        coupling_start=None if scn.coupling is None else scn.coupling.start,
                        duration=scn.duration, start_x=[w.start.x for w in scn.walkers],
                        scenario_text=text, sinks=sinks, floor=scn.floor is not None)


def _synchronized_steps(trs) -> dict:
    """Each neighbour pair's synchronized steps (times, step phases; sync.locked_steps_mask): the
    locked bouts a noisy run's Rerun recording marks."""
    from entrain.recording.rerun import neighbour_pairs

    out = {}
    for a, b in neighbour_pairs(list(trs)):
        t, psi, locked = sync.locked_steps_mask(trs[a], trs[b])
        out[(a, b)] = (t[locked], psi[locked])
    return out


def _floor_phases(run: Run) -> dict:
    """Each walker's n:m phase to the floor at its steps: {name: (times, degrees)} (the
    walkers the summary's floor block measured)."""
    from entrain.analysis import floor as fa

    fl = run.system.floor
    t, d, _ = fa.point_motion(fl, run.system.floor_record, fa.floor_point(fl))
    motion = getattr(fl, "motion", None)
    freq = motion.frequency_hint() if motion is not None else None
    phases = {}
    for name, tr in run.runs:
        if run.summary.floor.walkers.get(name) is None:
            continue
        te = fa.step_times(tr)
        theta = fa.floor_phase_at(te, frequency=freq, phase=motion.phase if freq else 0.0, t=t, z=d) \
            if len(te) else te
        phases[name] = (te, fa.nm_phase(theta))
    return phases


class RerunRecording:
    """<name>.rrd: the Rerun recording of the bodies, signals, each pair's Δx and relative
    phase, the stride periods and events, a moving floor's deck and motion, with the scenario
    and summary as documents."""

    def wanted(self, scn):
        """When the scenario's output asks for it (``output.rerun``)."""
        return scn.output.rerun

    def write(self, run: Run, folder: Path) -> dict:
        """Finish and close the run's recording (the live one, else a new <name>.rrd): coupling
        signals, relative phases, stride periods, summary and any moving floor; its key and file name."""
        from entrain.analysis import floor as fa
        from entrain.recording.rerun import coupling_series, neighbour_pairs

        rec = run.recording or open_recording(run.scn, folder / f"{run.scn.name}.rrd")
        trs = dict(run.runs)
        files = {"rerun": f"{run.scn.name}.rrd"}
        floor = None
        if run.scn.floor is not None:
            xs = np.concatenate([tr.q[:, 0] for _, tr in run.runs if len(tr.t)] or [np.zeros(1)])
            xs = xs[np.isfinite(xs)] if np.isfinite(xs).any() else np.zeros(1)
            floor = dict(floor=run.system.floor, floor_record=run.system.floor_record, terrain=run.terrain,
                         x_from=float(xs.min()) - 2.0, x_to=float(xs.max()) + 3.0, floor_phases=_floor_phases(run),
                         point_x=fa.floor_point(run.system.floor))
        try:
            rec.finish(run.runs, coupling_series(run.system.signals) if run.scn.coupling is not None else None,
                       relative_phase={(a, b): sync.relative_phase(trs[a], trs[b])
                                       for a, b in neighbour_pairs(list(trs))},
                       stride_periods={w: tuple(gait.strides(tr, 0)[:, :2].T) for w, tr in run.runs},
                       summary=replace(run.summary, files={**run.summary.files, **files}).markdown(
                           run.scn.name, rec.recording_id), floor=floor,
                       synchronized_steps=_synchronized_steps(trs) if any(tr.params.noise.on for tr in trs.values())
                       else None)
        finally:
            rec.close()
        return files


class FloorFigure:
    """floor.png: a moving floor's displacement and acceleration at its most moving point over
    the run, and each walker's phase to it at its steps."""

    def wanted(self, scn):
        """With figures on (``output.figures``) and a moving floor."""
        return scn.output.figures and scn.floor is not None

    def write(self, run: Run, folder: Path) -> dict:
        """Draw floor.png; its key and file name."""
        from entrain.analysis import floor as fa

        fl = run.system.floor
        x = fa.floor_point(fl)
        t, d, a = fa.point_motion(fl, run.system.floor_record, x)
        figures.floor_plot(t, d, a, _floor_phases(run), [name for name, _ in run.runs], folder / "floor.png",
                           title=f"{run.scn.name}: the {run.summary.floor.kind}"
                           + (f" at x = {x:.1f} m" if x is not None else ""))
        return {"floor": "floor.png"}


class Figures:
    """PNG figures: stick strips, synchronization, traces, limit cycles, step convergence and,
    with analysis.dynamics, return maps."""

    def wanted(self, scn):
        """When the scenario's output asks for figures (``output.figures``)."""
        return scn.output.figures

    def write(self, run: Run, folder: Path) -> dict:
        """Draw the run's figures: stick strips, sync.png with two walkers or more, and each walker's
        traces, limit cycles, steps and (with dynamics) return map; their keys and file names."""
        scn, runs, terrain, files = run.scn, run.runs, run.terrain, {}
        t_last = max(tr.t[-1] for _, tr in runs)
        figures.stick_strip(runs, folder / "sticks.png", max(0.0, t_last - 3.0), t_last, 0.1, terrain,
                            title=f"{scn.name}: the last 3 s, every 0.1 s")
        files["sticks"] = "sticks.png"
        if scn.coupling is not None and scn.coupling.start >= 3.0:
            t_on = scn.coupling.start
            figures.stick_strip(runs, folder / "sticks_before_coupling.png", t_on - 3.0, t_on, 0.1, terrain,
                                title=f"{scn.name}: the 3 s before the coupling is switched on")
            files["sticks_before_coupling"] = "sticks_before_coupling.png"
        if len(runs) > 1:
            figures.sync_plot(runs, folder / "sync.png", None if scn.coupling is None else scn.coupling.start,
                              title=scn.name)
            files["sync"] = "sync.png"
        for name, tr in runs:
            f = figures.traces(name, tr, folder / f"traces_{name}.png", max(0.0, tr.t[-1] - 5.0), tr.t[-1])
            files[f"traces_{name}"] = f.name
            a = scn.analysis.start if scn.analysis.start is not None else 0.5 * tr.t[-1]
            f = figures.phase_portraits(name, tr, folder / f"limit_cycle_{name}.png", a, tr.t[-1])
            files[f"limit_cycle_{name}"] = f.name
            f = figures.convergence(name, tr, folder / f"steps_{name}.png")
            files[f"steps_{name}"] = f.name
            dyn = run.summary.walkers[name].dynamics
            obs = dyn.stride_observables if dyn is not None else []
            if len(obs) > 2:
                f = figures.return_map(name, np.array(obs), folder / f"return_map_{name}.png", terrain=terrain)
                files[f"return_map_{name}"] = f.name
        return files


OUTPUTS = [StridesCsv(), PhaseCsv(), RerunRecording(), Figures(), FloorFigure()]
