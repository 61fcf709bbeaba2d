"""Continuation sweeps: hold each value, start the next from the state reached; up the grid,
then back down (for hysteresis). Figures are taken over the second half of each hold.

Resumable: before each row is appended, the state after it (the system's ``snapshot()``: noise
states, coupling and floor state included) and the row itself are written to ``snapshot.npz``
(plain arrays and JSON text, read with ``allow_pickle=False``: a planted file cannot execute
code). A resumed run restores that state and adds the row if the crash came between the two
writes, so the rows equal those of an uninterrupted run. A base with a moving floor is held on
it (``build.build_system``), the deck's state carried from hold to hold.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from entrain.analysis import gait, sync
from entrain.analysis.bifurcation import bifurcation_diagram, headline, hysteresis_plot
from entrain.analysis.chaos import recurrence_period
from entrain.recording.files import atomic_write_bytes, atomic_write_json, free_name, move_aside
from entrain.walkers.snapshot import Snapshot
from entrain.walkers.trajectory import Trajectory

from .build import build_system
from .grid import continuation_values, continued_parameter
from .results import GAIT_KEYS, SYNC_KEYS, RowsFile, encode
from .spec import Scenario
from .summary import SweepSummary

MAX_FALLS = 3  # consecutive falls that end a pass; after fewer, go on from a standing state
SNAPSHOT = "snapshot.npz"


def continuation_header(sw, base: Scenario) -> list[str]:
    """The columns of a continuation sweep's rows: index, the continued parameter, direction, the
    gait figures, period, stride_lengths, restarted_from and, with two walkers or more, ``sync.*``."""
    _, pname = continued_parameter(sw.vary[0].paths[0], base)
    # restarted_from: the value whose standing state this hold started from, when the hold before
    # it fell (empty: from the state the previous hold reached)
    header = ["index", pname, "direction"] + list(GAIT_KEYS) + ["period", "stride_lengths", "restarted_from"]
    if len(base.walkers) > 1:
        header += [f"sync.{k}" for k in SYNC_KEYS]
    return header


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


# --- the system's state, in snapshot.npz ----------------------------------------------------------
def _value_in(snap: Snapshot, wi, pname) -> float:
    """The continued value a snapshot was taken at: the walker's parameter, or the terrain's."""
    w = snap.meta["walkers"][wi or 0]
    return float(w["terrain"][1][pname] if wi is None else w["params"][pname])


def _save(path: Path, digest: str, state: dict, index: int, row: dict) -> None:
    """The state after row ``index`` and the row, in one file (written atomically)."""
    extra = {"digest": digest, "index": index, "row": row, "falls": state["falls"]}
    atomic_write_bytes(path, Snapshot.to_bytes([state["last"], *state["goods"]], extra))


def _load(path: Path, digest: str):
    """(state, index, row) from a snapshot of this sweep, or None (absent, unreadable, of
    another sweep). Never unpickles: object arrays are refused."""
    try:
        snaps, meta = Snapshot.from_file(path)
        if meta.get("digest") != digest:
            return None
        state = {"last": snaps[0], "goods": snaps[1:], "falls": int(meta["falls"])}
        index, row = int(meta["index"]), meta["row"]
        if not isinstance(row, dict) or not state["goods"] or index < 0:
            raise ValueError("malformed")
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError, json.JSONDecodeError):
        return None
    return state, index, row


def _set_aside(out_dir: Path, why: str) -> None:
    """A snapshot that cannot be resumed (unreadable, of another sweep, malformed) and the rows
    that depend on it are renamed, never deleted: ``snapshot.npz.unresumable-N`` and
    ``rows.unresumable.csv`` (``-N`` when one is there already)."""
    if os.path.lexists(out_dir / SNAPSHOT):
        move_aside(out_dir / SNAPSHOT, "unresumable")
    rows = out_dir / "rows.csv"
    if rows.exists():
        target = out_dir / "rows.unresumable.csv"
        rows.rename(target if not os.path.lexists(target) else free_name(target, why))


def run_continuation(sw, out_dir: Path, digest: str, progress=None, limit=None, log=None) -> SweepSummary:
    """Run continuation sweep ``sw`` into ``out_dir``, resuming from its snapshot.npz, at most
    ``limit`` new holds; its summary, also written to summary.json (with the bifurcation figures
    once every value is done)."""
    base = Scenario.model_validate(sw.base)
    wi, pname = continued_parameter(sw.vary[0].paths[0], base)
    points = continuation_values(sw)
    names = [w.name for w in base.walkers]
    header = continuation_header(sw, base)

    def axes(i):
        return [encode(pname, points[i][0]), points[i][1]] if 0 <= i < len(points) else None

    snap_path = out_dir / SNAPSHOT
    loaded = _load(snap_path, digest) if snap_path.exists() else None
    system = build_system(base)
    if loaded is not None:
        try:  # a snapshot with the right digest can still be malformed (edited, planted): try it first
            for snap in (loaded[0]["last"], *loaded[0]["goods"]):
                system.restore(snap)
                _value_in(snap, wi, pname)
        except (IndexError, ValueError, KeyError, TypeError, AttributeError) as e:
            loaded = None
            _set_aside(out_dir, "malformed")
            system = build_system(base)
            if log is not None:
                log(f"{sw.name}: {SNAPSHOT} could not be restored ({type(e).__name__}); set aside, starting anew")
    if loaded is None and (out_dir / "rows.csv").exists():  # rows without their state: set aside
        _set_aside(out_dir, "unresumable")
    rows = RowsFile(out_dir / "rows.csv", header, digest, axes)
    walker = system.walkers[wi or 0]  # the one analysed
    hold = sw.continuation.hold
    # last: the state after the latest hold; goods: the latest states that stood (newest last);
    # falls: holds that fell in a row
    if loaded is not None:
        state, index, row = loaded
        extra = [i for i in rows.rows if i > index]
        for i in extra:  # cannot happen (the snapshot is written first); never trust them
            del rows.rows[i]
        if index not in rows.rows:  # the crash came between the snapshot and the row
            rows.add(index, row)
        system.restore(state["last"])
    else:
        rows.rows.clear()
        system.run(sw.continuation.settle)
        state = {"last": system.snapshot(), "falls": 0}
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
            restarted_from = None
            if not standing and (first_down or state["falls"] < MAX_FALLS):
                # go on from a state that stood: the last one, or after k falls in a row the one
                # k values back (a gait can survive a hold and still be on its way down)
                good = goods[-min(max(state["falls"], 1), len(goods))]
                system.restore(good)
                restarted_from = _value_in(good, wi, pname)
                standing = True
            top_reached = _value_in(goods[-1], wi, pname)
            if not standing or (direction == "down" and value >= top_reached):
                row = {pname: value, "direction": direction, "status": "not_reached"}
            else:
                _set_value(system, wi, pname, value)
                for w in system.walkers:  # analyse this hold only
                    w.trajectory = Trajectory(w.params, w.dt)
                t0 = walker.state.t
                system.run(hold)
                s = gait.summary(walker.trajectory, t0 + 0.5 * hold, t0 + hold)
                st = gait.strides(walker.trajectory, 0)
                st = st[(st[:, 0] >= t0 + 0.5 * hold) & (st[:, 0] + st[:, 1] <= t0 + hold)]
                row = {pname: value, "direction": direction, **{k: getattr(s, k) for k in GAIT_KEYS},
                       "period": recurrence_period(st[:, 2]) if len(st) >= 4 else None,
                       "stride_lengths": [float(v) for v in st[:, 2]], "restarted_from": restarted_from}
                if len(names) > 1:
                    pair = sync.pair_sync(system.walkers[0].trajectory, system.walkers[1].trajectory,
                                          t0 + 0.5 * hold, t0 + hold)
                    row.update({f"sync.{k}": getattr(pair, k) for k in SYNC_KEYS})
                state["last"] = system.snapshot()
                if all(w.running for w in system.walkers):
                    state["goods"] = state["goods"][-(MAX_FALLS - 1):] + [state["last"]]
                    state["falls"] = 0
                else:
                    state["falls"] += 1
                new_runs += 1
            row = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in row.items()}
            _save(snap_path, digest, state, idx, row)  # the state and the row, committed together
            rows.add(idx, row)
            if progress:
                progress(len(rows.rows), len(points))
    finally:
        rows.close()
    records = rows.records()
    summary = SweepSummary(sweep=sw.name, mode="continuation", n_rows=len(records), n_grid=len(points),
                           complete=len(records) == len(points), vary=[sw.vary[0].column], hold=hold,
                           transitions=headline(records, pname))
    if summary.complete:
        hysteresis_plot(records, pname, out_dir / "bifurcation.png", title=sw.name)
        bifurcation_diagram(records, pname, out_dir / "bifurcation_diagram.png", title=sw.name)
        summary.figure = "bifurcation.png"
        summary.diagram = "bifurcation_diagram.png"
    atomic_write_json(out_dir / "summary.json", summary.to_json())
    return summary
