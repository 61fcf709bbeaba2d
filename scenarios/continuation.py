"""Continuation sweeps: hold each value, start the next from the state reached; up the grid,
then back down. Resumable from a snapshot written after every value."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

from entrain.analysis import gait, sync
from entrain.analysis.chaos import recurrence_period
from entrain.analysis.bifurcation import bifurcation_diagram, headline, hysteresis_plot
from entrain.coupling import CoupledSystem

from entrain.recording.files import atomic_write_bytes, atomic_write_json
from .schema import Scenario
from .sweep import GAIT_KEYS, SYNC_KEYS, RowsFile, continued_parameter
from entrain.walkers.trajectory import Trajectory


MAX_FALLS = 3  # consecutive falls that end a pass; after fewer, go on from a standing state


def _grid(sw):
    v = sw.vary[0]
    up = v.grid()
    step = abs(up[1] - up[0]) if len(up) > 1 else abs(v.step or 0.1)
    down = []
    if sw.continuation.down_to is not None and step > 0:
        n = int(math.floor((up[-1] - sw.continuation.down_to) / step + 1e-9))
        down = [round(up[-1] - k * step, 12) for k in range(1, n + 1)]
    return [(x, "up") for x in up] + [(x, "down") for x in down]


def _set_value(system, wi, pname, value):
    """Set the continued parameter: one walker's, or the floor under all of them (continued
    at the first walker's hip, see Terrain.continued)."""
    if wi is None:
        w0 = system.walkers[0]
        terrain = w0.terrain.continued(pname, value, float(w0.state.y[0]))
        for w in system.walkers:
            w.terrain = terrain
    else:
        system.walkers[wi].params = system.walkers[wi].params.with_overrides({pname: value})


def _value_in(snap, wi, pname):
    return float(getattr(snap["terrain"], pname) if wi is None else snap["walkers"][wi][2].get(pname))


def _snapshot(system) -> dict:
    return {"walkers": [(w.state.copy(), w.status, w.params, w.trajectory.status, w.trajectory.fall_time,
                         w.trajectory.reason) for w in system.walkers],
            "last_td": system._last_td.copy(), "vs": system._vs.copy(), "terrain": system.walkers[0].terrain}


def _restore(system, snap):
    for w, (state, status, params, tstatus, ftime, reason) in zip(system.walkers, snap["walkers"]):
        w.state, w.status, w.params = state.copy(), status, params
        w.trajectory = Trajectory(w.params, w.dt, status=tstatus, fall_time=ftime, reason=reason)
    for w in system.walkers:
        w.terrain = snap["terrain"]
    system._last_td[:] = snap["last_td"]
    system._vs[:] = snap["vs"]


def run_continuation(sw, out_dir: Path, progress=None, limit=None) -> dict:
    from .runner import build_coupling, build_walkers

    base = Scenario.model_validate(sw.base)
    wi, pname = continued_parameter(sw.vary[0].paths[0])
    points = _grid(sw)
    names = [w.name for w in base.walkers]
    header = ["index", pname, "direction"] + list(GAIT_KEYS) + ["period", "stride_lengths"]
    if len(names) > 1:
        header += [f"sync.{k}" for k in SYNC_KEYS]
    rows = RowsFile(out_dir / "rows.csv", header)
    snap_path = out_dir / "snapshot.pkl"
    system = CoupledSystem(build_walkers(base), build_coupling(base))
    walker = system.walkers[wi or 0]  # the one analysed
    hold = sw.continuation.hold
    # last: the state after the latest hold; goods: the latest states that stood (newest last);
    # falls: holds that fell in a row
    if rows.rows and snap_path.exists():
        state = pickle.loads(snap_path.read_bytes())
        if "goods" not in state:  # a snapshot written before goods were kept
            state = {"last": state["last"], "goods": [state["good"]], "falls": 0}
        _restore(system, state["last"])
    else:
        rows.rows.clear()
        system.run(sw.continuation.settle)
        state = {"last": _snapshot(system), "falls": 0}
        state["goods"] = [state["last"]]
    new_runs = 0
    try:
        for idx, (value, direction) in enumerate(points):
            if idx in rows.rows:
                continue
            if limit is not None and new_runs >= limit:
                break
            first_down = direction == "down" and (idx == 0 or points[idx - 1][1] == "up")
            if first_down:
                state["falls"] = 0
            standing = all(w.running for w in system.walkers)
            goods = state["goods"]
            if not standing and (first_down or state["falls"] < MAX_FALLS):
                # go on from a state that stood: the last one, or after k falls in a row the one
                # k values back (a gait can survive a hold and still be on its way down)
                _restore(system, goods[-min(max(state["falls"], 1), len(goods))])
                standing = True
            top_reached = _value_in(goods[-1], wi, pname)
            if not standing or (direction == "down" and value >= top_reached):
                rows.add(idx, {pname: value, "direction": direction, "status": "not_reached"})
            else:
                _set_value(system, wi, pname, value)
                for w in system.walkers:  # analyse this hold only
                    w.trajectory = Trajectory(w.params, w.dt)
                t0 = walker.state.t
                system.run(hold)
                s = gait.summary(walker.trajectory, t0 + 0.5 * hold, t0 + hold)
                st = gait.strides(walker.trajectory, 0)
                st = st[(st[:, 0] >= t0 + 0.5 * hold) & (st[:, 0] + st[:, 1] <= t0 + hold)]
                row = {pname: value, "direction": direction, **{k: s[k] for k in GAIT_KEYS},
                       "period": recurrence_period(st[:, 2]) if len(st) >= 4 else None,
                       "stride_lengths": " ".join(f"{v:.6f}" for v in st[:, 2])}
                if len(names) > 1:
                    pair = sync.pair_sync(system.walkers[0].trajectory, system.walkers[1].trajectory,
                                          t0 + 0.5 * hold, t0 + hold)
                    row.update({f"sync.{k}": pair[k] for k in SYNC_KEYS})
                rows.add(idx, row)
                state["last"] = _snapshot(system)
                if all(w.running for w in system.walkers):
                    state["goods"] = state["goods"][-(MAX_FALLS - 1):] + [state["last"]]
                    state["falls"] = 0
                else:
                    state["falls"] += 1
                atomic_write_bytes(snap_path, pickle.dumps(state))
                new_runs += 1
            if progress:
                progress(len(rows.rows), len(points))
    finally:
        rows.close()
    records = rows.records()
    summary = {"sweep": sw.name, "mode": "continuation", "rows": "rows.csv", "n_rows": len(records),
               "n_grid": len(points), "complete": len(records) == len(points), "vary": [sw.vary[0].column],
               "hold": hold, **headline(records, pname)}
    if summary["complete"]:
        hysteresis_plot(records, pname, out_dir / "bifurcation.png", title=sw.name)
        bifurcation_diagram(records, pname, out_dir / "bifurcation_diagram.png", title=sw.name)
        summary["figure"] = "bifurcation.png"
        summary["diagram"] = "bifurcation_diagram.png"
    atomic_write_json(out_dir / "summary.json", summary)
    return summary
