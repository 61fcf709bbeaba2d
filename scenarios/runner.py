"""Run a scenario: build its walkers, advance them, write summary.json, strides.csv, the
Rerun recording and figures into the output folder (each file written atomically)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from entrain.analysis import figures, gait, perturbation, sync
from entrain.analysis import floor as floor_analysis
from entrain.coupling import CoupledSystem, Coupling, Edge, PulseRule, TonicRule, chain, leader_follower, mutual
from entrain.coupling.floor import FloorSystem
from entrain.walkers import Bumps, Flat, ParamChange, Profile, Push, Sinusoid, Slope, Start, Walker

from entrain.recording.files import atomic_write_csv, atomic_write_json
from .schema import Scenario


def build_terrain(scn: Scenario):
    t = scn.terrain
    if t.type == "flat":
        return Flat()
    if t.type == "slope":
        return Slope(t.grade, t.start)
    if t.type == "sinusoid":
        return Sinusoid(t.amplitude, t.wavelength, t.start)
    if t.type == "profile":
        return Profile(tuple(map(tuple, t.points)))
    return Bumps(t.height, t.width, scn.seed if t.seed is None else t.seed, t.start, t.length)


def build_walkers(scn: Scenario) -> list[Walker]:
    terrain = build_terrain(scn)
    record_interval = 1.0 / scn.output.log_rate
    out = []
    for spec in scn.walkers:
        pushes = [Push(p.body, p.force, p.start, p.duration) for p in scn.perturbations if p.walker == spec.name]
        schedule = [ParamChange(s.time, dict(s.set), s.ramp) for s in scn.schedule if s.walker == spec.name]
        out.append(Walker(spec.walker_params(), terrain, Start(spec.start.x, spec.start.lead, spec.start.spread),
                          dt=scn.dt, method=scn.integration.method, locate_events=scn.integration.locate_events,
                          fall_height=scn.integration.fall_height, record_interval=record_interval,
                          pushes=pushes, schedule=schedule, name=spec.name))
    return out


def build_coupling(scn: Scenario) -> Coupling | None:
    c = scn.coupling
    if c is None:
        return None
    names = [w.name for w in scn.walkers]
    if c.edges is not None:
        edges = [Edge(e.listener, e.source, e.pulse_gain, e.tonic_gain, e.offset) for e in c.edges]
    elif c.topology == "mutual":
        edges = mutual(names)
    elif c.topology == "leader_follower":
        edges = leader_follower(names, c.leader)
    else:
        edges = chain(names, two_way=c.topology == "chain")
    pulse = None if c.pulse is None else PulseRule(**c.pulse.model_dump())
    tonic = None if c.tonic is None else TonicRule(**c.tonic.model_dump())
    return Coupling(pulse=pulse, tonic=tonic, edges=tuple(edges), start=c.start)


def _clean(obj):
    """JSON-safe: NaN/inf become None."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def simulate_scenario(scn: Scenario, progress=None, log=None):
    """Run a scenario without writing anything: (summary, runs, system), where runs is a list
    of (walker name, Trajectory) and system the CoupledSystem (its coupling signals)."""
    walkers = build_walkers(scn)
    if scn.floor is not None:
        system = FloorSystem(walkers, scn.floor.build(), build_coupling(scn))
    else:
        system = CoupledSystem(walkers, build_coupling(scn))
    system.run(scn.duration, progress)
    runs = [(w.name, w.trajectory) for w in walkers]
    t_end = scn.analysis.end
    summary = {"scenario": scn.name, "duration": scn.duration, "dt": scn.dt, "seed": scn.seed,
               "walkers": {}, "files": {}}
    for name, tr in runs:
        s = gait.summary(tr, scn.analysis.start, t_end)
        s["reason"] = tr.reason
        pushes = [p for p in scn.perturbations if p.walker == name]
        if pushes:  # recovery from the walker's first push
            s["recovery"] = perturbation.recovery(tr, min(p.start for p in pushes))
        summary["walkers"][name] = s
    if scn.analysis.dynamics:
        from entrain.analysis import chaos

        for w in walkers:
            if w.running:
                dyn = chaos.gait_dynamics(w, log=log)
                if "observables" in dyn:  # time, stride length, period, hip height, thigh angle, rate
                    dyn["stride_observables"] = dyn.pop("observables").tolist()
                summary["walkers"][w.name]["dynamics"] = dyn
    if scn.floor is not None:
        t_from = scn.analysis.start if scn.analysis.start is not None else 0.5 * scn.duration
        summary["floor"] = floor_analysis.floor_summary(system.floor, system.floor_record, runs, t_from,
                                                          t_end if t_end is not None else scn.duration)
    if len(runs) > 1:
        summary["sync"] = {}
        for i, (na, ta) in enumerate(runs):
            for nb, tb in runs[i + 1:]:
                summary["sync"][f"{na}~{nb}"] = sync.pair_sync(ta, tb, scn.analysis.start, t_end)
    return _clean(summary), runs, system


def _write_floor_recording(scn, out_dir, system, runs, summary):
    """The moving floor's entities (deck, its displacement, each walker's phase to it) in
    <name>_floor.rrd, which the viewer merges with <name>.rrd (same recording id)."""
    from entrain.recording.floor_rerun import write_floor_recording

    block = summary["floor"]
    x = floor_analysis.floor_point(system.floor)
    t, d, _ = floor_analysis.point_motion(system.floor, system.floor_record, x)
    motion = getattr(system.floor, "motion", None)
    freq = motion.frequency_hint() if motion is not None else None
    phases = {}
    for name, tr in runs:
        if block["walkers"].get(name) is None:
            continue
        te = floor_analysis.step_times(tr)
        theta = floor_analysis.floor_phase_at(te, frequency=freq, phase=motion.phase if freq else 0.0,
                                              t=t, z=d) if len(te) else te
        phases[name] = (te, floor_analysis.nm_phase(theta))
    xs = np.concatenate([tr.q[:, 0] for _, tr in runs if len(tr.t)] or [np.zeros(1)])
    write_floor_recording(out_dir / f"{scn.name}_floor.rrd", scn.name, system.floor, system.floor_record,
                          system.walkers[0].terrain, float(xs.min()) - 2.0, float(xs.max()) + 3.0, phases)
    summary["files"]["rerun_floor"] = f"{scn.name}_floor.rrd"


def run_scenario(scn: Scenario, out_dir: Path, progress=None, log=print) -> dict:
    """Run and write every output; returns the summary written to summary.json."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    summary, runs, system = simulate_scenario(scn, progress, log)
    terrain = system.walkers[0].terrain
    stride_rows = []
    for name, tr in runs:
        for foot in (0, 1):
            for row in gait.strides(tr, foot):
                stride_rows.append([name, "right" if foot == 0 else "left", *map(float, row)])
        if tr.status != "ok":
            log(f"{scn.name}: walker {name} {tr.status}: {tr.reason}")
    atomic_write_csv(out_dir / "strides.csv",
                     ["walker", "foot", "start_time", "period", "length", "stance_time", "speed"], stride_rows)
    summary["files"]["strides"] = "strides.csv"
    if scn.output.rerun:
        from entrain.recording.rerun import coupling_series, write_recording

        series = coupling_series(system.signals) if scn.coupling is not None else None
        write_recording(out_dir / f"{scn.name}.rrd", scn.name, runs, terrain, series)
        summary["files"]["rerun"] = f"{scn.name}.rrd"
        if scn.floor is not None:
            _write_floor_recording(scn, out_dir, system, runs, summary)
    if scn.output.figures:
        t_last = max(tr.t[-1] for _, tr in runs)
        figures.stick_strip(runs, out_dir / "sticks.png", max(0.0, t_last - 3.0), t_last, 0.1, terrain,
                            title=f"{scn.name}: the last 3 s, every 0.1 s")
        summary["files"]["sticks"] = "sticks.png"
        if scn.coupling is not None and scn.coupling.start >= 3.0:
            t_on = scn.coupling.start
            figures.stick_strip(runs, out_dir / "sticks_before_coupling.png", t_on - 3.0, t_on, 0.1, terrain,
                                title=f"{scn.name}: the 3 s before the coupling is switched on")
            summary["files"]["sticks_before_coupling"] = "sticks_before_coupling.png"
        if len(runs) > 1:
            figures.sync_plot(runs, out_dir / "sync.png", None if scn.coupling is None else scn.coupling.start,
                              title=scn.name)
            summary["files"]["sync"] = "sync.png"
        for name, tr in runs:
            f = figures.traces(name, tr, out_dir / f"traces_{name}.png", max(0.0, tr.t[-1] - 5.0), tr.t[-1])
            summary["files"][f"traces_{name}"] = f.name
            a = scn.analysis.start if scn.analysis.start is not None else 0.5 * tr.t[-1]
            f = figures.phase_portraits(name, tr, out_dir / f"limit_cycle_{name}.png", a, tr.t[-1])
            summary["files"][f"limit_cycle_{name}"] = f.name
            f = figures.convergence(name, tr, out_dir / f"steps_{name}.png")
            summary["files"][f"steps_{name}"] = f.name
            obs = summary["walkers"][name].get("dynamics", {}).get("stride_observables")
            if obs and len(obs) > 2:
                wave = scn.terrain.wavelength if scn.terrain.type == "sinusoid" else None
                f = figures.return_map(name, np.array(obs), out_dir / f"return_map_{name}.png",
                                       wavelength=wave, start=getattr(scn.terrain, "start", None) or 0.0)
                summary["files"][f"return_map_{name}"] = f.name
    atomic_write_json(out_dir / "summary.json", summary)
    return summary
