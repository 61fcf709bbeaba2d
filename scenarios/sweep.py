"""Sweeps: one engine for every "figure against a parameter" study.

A sweep file (``kind: sweep``) names a base scenario and the parameters to vary over a grid
(explicit values or from/to/step; several parameters give the product grid).

- ``mode: independent``: every grid point is its own run from the start state, executed by a
  pool of local processes (all cores by default) or on Dask (``--address``, or a local Dask
  cluster with ``--dask``): the same file, no code change. Each finished run is appended to
  the rows file at once (flushed to disk), and a rerun skips the rows already there.
- ``mode: continuation``: one run that holds each value for ``hold`` seconds and starts the next
  from the state reached (up the grid, then back down to ``down_to``), for hysteresis. Figures
  are taken over the second half of each hold. A snapshot after every value makes it resumable.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from entrain.recording.files import atomic_write_csv, atomic_write_json
from .schema import Scenario, Strict

GAIT_KEYS = ("status", "fall_time", "speed", "stride_length", "stride_period", "duty_factor",
             "double_support", "flight", "n_strides", "gait")
RECOVERY_KEYS = ("recovered", "steps_to_recover", "recovery_time", "max_step_deviation", "steps_after")
DYNAMICS_KEYS = ("gait_class", "period", "lyapunov_per_s", "leading_multiplier")  # with analysis.dynamics
STEPS_KEPT = 15  # relative step lengths after a push kept per row (for the recovery plot)
SYNC_KEYS = ("locked", "plv", "relative_phase_deg", "period_ratio", "dx_max_late")
FLOOR_KEYS = ("locked", "plv", "locked_fraction", "longest_locked_bout", "relative_phase_deg")  # 1:1 with steps


class StridePhase(Strict):
    walker: int = Field(0, ge=0, description="index of the walker whose stride defines the phase")
    after: float = Field(10.0, ge=0, description="the stride that begins with this walker's first right touchdown after this time (s)")


class Vary(Strict):
    path: str | list[str] = Field(description="dot path into the base scenario, e.g. walkers.0.u0 or "
                                              "walkers.1.params.l1; a list moves several fields together")
    scale: list[float] | None = Field(None, description="with a list of paths: path k is set to scale[k] x value")
    label: str | None = Field(None, description="column name of this axis (default: the path)")
    stride_phase: StridePhase | None = Field(None, description="values are phases (0..1) of a stride of the "
                                             "unperturbed base run, set as times (for push onsets)")
    values: list[float] | None = None
    from_: float | None = Field(None, alias="from")
    to: float | None = None
    step: float | None = None

    @model_validator(mode="after")
    def _grid(self):
        if self.scale is not None and len(self.scale) != len(self.paths):
            raise ValueError(f"scale has {len(self.scale)} entries for {len(self.paths)} paths")
        ranged = (self.from_, self.to, self.step)
        if self.values is None and any(v is None for v in ranged):
            raise ValueError("give either values or from, to and step")
        if self.values is not None and any(v is not None for v in ranged):
            raise ValueError("give either values or from/to/step, not both")
        if self.values is not None and not self.values:
            raise ValueError("the grid is empty (values: [])")
        if self.values is None:
            if self.step == 0 or (self.to - self.from_) * self.step < 0:
                raise ValueError(f"step {self.step} has the wrong sign to go from {self.from_} to {self.to}")
        return self

    @property
    def paths(self) -> list[str]:
        return [self.path] if isinstance(self.path, str) else list(self.path)

    @property
    def column(self) -> str:
        return self.label or self.paths[0]

    def assignment(self, value, stride=None) -> dict:
        """The fields this axis sets for one of its values; with ``stride_phase``, ``stride`` =
        (start time, period) of the reference stride maps a phase to a time."""
        if self.stride_phase is not None and stride is not None:
            value = stride[0] + value * stride[1]
        scale = self.scale or [1.0] * len(self.paths)
        return {p: (value if s == 1.0 else s * value) for p, s in zip(self.paths, scale)}

    def grid(self) -> list[float]:
        if self.values is not None:
            return list(self.values)
        n = int(math.floor((self.to - self.from_) / self.step + 1e-9)) + 1
        return [round(self.from_ + i * self.step, 12) for i in range(n)]


class Continuation(Strict):
    hold: float = Field(10.0, gt=0, description="s at each value; figures over its second half")
    settle: float = Field(10.0, ge=0, description="s at the base scenario's values before the first")
    down_to: float | None = Field(None, description="after going up the grid, come back down to this value")


class Sweep(Strict):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_\-]+$")
    kind: Literal["sweep"]
    description: str = ""
    base: dict = Field(description="a simulation scenario (its fields inline)")
    vary: list[Vary] = Field(min_length=1)
    mode: Literal["independent", "continuation"] = "independent"
    continuation: Continuation = Field(default_factory=Continuation)

    @model_validator(mode="after")
    def _continuation(self):
        if self.mode == "continuation" and len(self.vary) != 1:
            raise ValueError("a continuation sweep varies exactly one parameter")
        return self


def _set_path(data: dict, path: str, value):
    """Set a dot path (ints index lists) in a scenario dict; KeyError names the bad part."""
    parts = path.split(".")
    node = data
    for i, p in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise KeyError(f"{'.'.join(parts[:i + 1])}: no item {p} (the list has {len(node)})")
            if last:
                node[int(p)] = value
            else:
                node = node[int(p)]
        elif isinstance(node, dict):
            if last:
                node[p] = value
            elif p not in node or node[p] is None:
                raise KeyError(f"{'.'.join(parts[:i + 1])}: no such section")
            else:
                node = node[p]
        else:
            raise KeyError(f"{'.'.join(parts[:i])} is a value, not a section")


def point_scenario(base: dict, assignment: dict) -> Scenario:
    """The base scenario with the sweep's values set (validated). The base is completed with
    its defaults first, so that a path may name any field (e.g. integration.locate_events)."""
    data = Scenario.model_validate(base).model_dump(mode="json")
    for path, value in assignment.items():
        _set_path(data, path, value)
    return Scenario.model_validate(data)


def sweep_problems(sw: Sweep) -> list[tuple[tuple, str]]:
    """Problems a sweep has beyond its own fields, as (key path, message): a base that is not a
    valid scenario, unknown parameter paths, values the base does not accept."""
    from pydantic import ValidationError

    try:
        Scenario.model_validate(sw.base)
    except ValidationError as e:
        return [(("base",) + tuple(err["loc"]), err["msg"]) for err in e.errors()]
    problems = []
    for i, v in enumerate(sw.vary):
        grid = v.grid()
        bad = False
        for value in (grid[0], grid[-1]):
            for path, field_value in v.assignment(value).items():
                try:
                    point_scenario(sw.base, {path: field_value})
                except KeyError as e:
                    problems.append((("vary", i, "path"), f"unknown parameter path {path!r} ({e.args[0]})"))
                    bad = True
                except ValidationError as e:
                    extra = [err for err in e.errors() if err["type"] == "extra_forbidden"]
                    if extra:
                        problems.append((("vary", i, "path"), f"unknown parameter path {path!r} (no such key)"))
                    else:
                        msgs = "; ".join(err["msg"].removeprefix("Value error, ") for err in e.errors())
                        problems.append((("vary", i, "path"), f"{path} = {field_value} is not accepted: {msgs}"))
                    bad = True
                if bad:
                    break
            if bad:
                break
        if sw.mode == "continuation":
            if continued_parameter(v.paths[0]) is None:
                problems.append((("vary", i, "path"), "continuation varies a walker parameter "
                                 "(walkers.N.u0 or walkers.N.params.NAME) or a terrain parameter "
                                 f"(terrain.NAME, e.g. terrain.amplitude), not {v.path!r}"))
            elif len(v.paths) > 1:
                problems.append((("vary", i, "path"), "continuation varies one path"))
    return problems


def continued_parameter(path: str):
    """What a continuation along ``path`` changes: (walker index, parameter name) for
    walkers.N.u0 and walkers.N.params.NAME, (None, field) for terrain.FIELD; None for any
    other path (a continuation cannot vary it)."""
    parts = path.split(".")
    if parts[0] == "walkers" and len(parts) == 3 and parts[2] == "u0" and parts[1].isdigit():
        return int(parts[1]), "u0"
    if parts[0] == "walkers" and len(parts) == 4 and parts[2] == "params" and parts[1].isdigit():
        return int(parts[1]), parts[3]
    if parts[0] == "terrain" and len(parts) == 2 and parts[1] not in ("type", "start", "seed"):
        return None, parts[1]
    return None


# --- rows -------------------------------------------------------------------------------------
def _keys(scn: Scenario, name: str) -> list[str]:
    pushed = any(p.walker == name for p in scn.perturbations)
    return (list(GAIT_KEYS) + (list(RECOVERY_KEYS) if pushed else [])
            + (list(DYNAMICS_KEYS) if scn.analysis.dynamics else []))


def _walker_values(scn, summary, name):
    s = summary["walkers"][name]
    if scn.analysis.dynamics:
        dyn = s.get("dynamics") or {}
        mu = dyn.get("floquet_multipliers") or []
        s = {**s, **{k: dyn.get(k) for k in ("gait_class", "period", "lyapunov_per_s")},
             "leading_multiplier": float(np.hypot(*mu[0])) if mu else None}
    out = {k: (s["recovery"][k] if k in RECOVERY_KEYS else s[k]) for k in _keys(scn, name)}
    if "steps_after" in out:
        out["steps_after"] = " ".join(f"{v:.5f}" for v in out["steps_after"][:STEPS_KEPT])
    return out


def result_columns(scn: Scenario) -> list[str]:
    names = [w.name for w in scn.walkers]
    if len(names) == 1:
        return _keys(scn, names[0]) + _floor_columns(scn)
    cols = [f"{n}.{k}" for n in names for k in _keys(scn, n)]
    cols += [f"sync.{k}" for k in SYNC_KEYS]
    return cols + _floor_columns(scn)


def result_row(scn: Scenario, summary: dict) -> dict:
    names = [w.name for w in scn.walkers]
    if len(names) == 1:
        return {**_walker_values(scn, summary, names[0]), **_floor_values(scn, summary)}
    row = {f"{n}.{k}": v for n in names for k, v in _walker_values(scn, summary, n).items()}
    pair = summary["sync"][f"{names[0]}~{names[1]}"]
    row.update({f"sync.{k}": pair[k] for k in SYNC_KEYS})
    return {**row, **_floor_values(scn, summary)}


def _floor_columns(scn: Scenario) -> list[str]:
    """The first walker's 1:1 synchrony of steps with a moving floor, and the floor's RMS
    acceleration (none without a floor)."""
    return [] if scn.floor is None else [f"floor.{k}" for k in FLOOR_KEYS] + ["floor.rms_acceleration"]


def _floor_values(scn: Scenario, summary: dict) -> dict:
    if scn.floor is None:
        return {}
    block = summary["floor"]
    steps = block["walkers"].get(scn.walkers[0].name) or {}
    steps = steps.get("steps") or {}
    return {**{f"floor.{k}": steps.get(k) for k in FLOOR_KEYS},
            "floor.rms_acceleration": block["response"]["rms_acceleration"]}


def reference_stride(scn: Scenario, phase: StridePhase) -> tuple[float, float]:
    """(start, period) of the stride of walker ``phase.walker`` that begins with its first right
    touchdown after ``phase.after``, in the base scenario without its perturbations."""
    from entrain.analysis import gait

    from .runner import simulate_scenario

    ref = scn.model_copy(deep=True)
    ref.perturbations = []
    ref.duration = phase.after + 4.0
    _, runs, _ = simulate_scenario(ref)
    td = gait.contacts(runs[phase.walker][1], 0)[:, 0]
    td = td[np.isfinite(td) & (td > phase.after)]
    if len(td) < 2:
        raise ValueError(f"no complete stride after {phase.after} s in the base run to define the phase")
    return float(td[0]), float(td[1] - td[0])


def run_point(base: dict, assignment: dict) -> dict:
    """Run one grid point (in a worker process) and return its result columns."""
    from .runner import simulate_scenario

    scn = point_scenario(base, assignment)
    summary, _, _ = simulate_scenario(scn)
    return result_row(scn, summary)


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return str(v)


class RowsFile:
    """The rows CSV: appended and flushed as each run finishes; on reopening, complete rows
    are kept (a torn last line from a crash is dropped) and their indices reported done."""

    def __init__(self, path: Path, header: list[str]):
        self.path, self.header = Path(path), header
        self.rows: dict[int, list[str]] = {}
        if self.path.exists():
            with open(self.path, newline="") as f:
                r = csv.reader(f)
                head = next(r, None)
                if head == header:
                    for row in r:
                        if len(row) == len(header) and row[0].isdigit():
                            self.rows[int(row[0])] = row
        self._rewrite()
        self._f = open(self.path, "a", newline="")
        self._w = csv.writer(self._f)

    def _rewrite(self):
        atomic_write_csv(self.path, self.header, [self.rows[i] for i in sorted(self.rows)])

    def add(self, index: int, values: dict):
        row = [str(index)] + [_fmt(values.get(h)) for h in self.header[1:]]
        self.rows[index] = row
        self._w.writerow(row)
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self):
        self._f.close()
        self._rewrite()  # sorted by index

    def records(self) -> list[dict]:
        return [dict(zip(self.header, self.rows[i])) for i in sorted(self.rows)]


TABLE_COLUMNS = ("direction", "status", "fall_time", "gait", "period", "gait_class", "lyapunov_per_s",
                 "leading_multiplier", "speed", "stride_length", "stride_period",
                 "steps_to_recover", "recovery_time", "sync.locked", "sync.plv", "sync.relative_phase_deg",
                 "sync.dx_max_late")


def rows_table(path: Path, axes: list[str], max_rows: int = 60) -> str:
    """The rows file as a plain-text table: the swept columns and the results a reader looks
    at first (every column is in the CSV); long sweeps show their first and last rows."""
    with open(path, newline="") as f:
        records = list(csv.DictReader(f))
    if not records:
        return "(no rows yet)"
    header = [c for c in records[0] if c in axes] + [c for c in TABLE_COLUMNS if c in records[0]]
    header += [c for c in records[0] if c.endswith(".status") and c not in header]

    def cell(v):
        try:
            x = float(v)
        except (TypeError, ValueError):
            return v or "-"
        return f"{x:.4g}" if x != int(x) or abs(x) >= 1e5 else f"{int(x)}"

    shown = records if len(records) <= max_rows else records[:max_rows - 10] + [None] + records[-10:]
    cells = [[cell(r[c]) for c in header] if r else ["..."] * len(header) for r in shown]
    widths = [max(len(h), *(len(row[i]) for row in cells)) for i, h in enumerate(header)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(header, widths))]
    lines += ["  ".join(v.ljust(w) for v, w in zip(row, widths)) for row in cells]
    if len(records) > max_rows:
        lines.append(f"({len(records)} rows; all of them, with every column, in {path})")
    return "\n".join(lines)


# --- executors --------------------------------------------------------------------------------
def _local_map(tasks, workers):
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(run_point, *args): i for i, args in tasks}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()


def _dask_map(tasks, address, workers):
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = {}
        for i, args in tasks:
            futures[client.submit(run_point, *args, pure=False)] = i
        for fut in as_completed(list(futures)):
            yield futures[fut], fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_sweep(sw: Sweep, out_dir: Path, *, workers: int | None = None, dask: bool = False,
              address: str | None = None, progress=None, limit: int | None = None) -> dict:
    """Run (or resume) a sweep, writing rows.csv and summary.json into out_dir.
    ``limit`` stops after that many new runs (for tests of interruption)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if sw.mode == "continuation":
        from .continuation import run_continuation

        return run_continuation(sw, out_dir, progress=progress, limit=limit)
    base_scn = Scenario.model_validate(sw.base)
    columns = [v.column for v in sw.vary]
    grid = list(itertools.product(*[v.grid() for v in sw.vary]))
    strides = {i: reference_stride(base_scn, v.stride_phase) for i, v in enumerate(sw.vary) if v.stride_phase}

    def assignment(point):
        out = {}
        for i, (v, value) in enumerate(zip(sw.vary, point)):
            out.update(v.assignment(value, strides.get(i)))
        return out

    header = ["index"] + columns + result_columns(base_scn)
    rows = RowsFile(out_dir / "rows.csv", header)
    todo = [(i, (sw.base, assignment(point))) for i, point in enumerate(grid) if i not in rows.rows]
    if limit is not None:
        todo = todo[:limit]
    done = len(rows.rows)
    if progress:
        progress(done, len(grid))
    results = _dask_map(todo, address, workers) if (dask or address) else _local_map(todo, workers)
    try:
        for i, res in results:
            rows.add(i, {**dict(zip(columns, grid[i])), **res})
            done += 1
            if progress:
                progress(done, len(grid))
    finally:
        rows.close()
    records = rows.records()
    summary = {"sweep": sw.name, "mode": sw.mode, "rows": "rows.csv", "n_rows": len(records),
               "n_grid": len(grid), "complete": len(records) == len(grid), "vary": columns,
               "status_counts": _status_counts(records)}
    if "sync.locked" in header:
        summary["locked_fraction"] = float(np.mean([r["sync.locked"] == "True" for r in records])) if records else None
    if summary["complete"] and records:
        summary["figure"] = _sweep_figure(sw, columns, header, records, out_dir)
    atomic_write_json(out_dir / "summary.json", summary)
    return summary


def _sweep_figure(sw, columns, header, records, out_dir):
    """The study's figure: a map for two axes, a profile for one."""
    from entrain.analysis import figures

    if len(columns) == 2:
        if "floor.plv" in header:
            key, label, lim, mark = "floor.plv", "PLV of steps with the floor", (0, 1), "floor.locked"
        elif "sync.plv" in header:
            key, label, lim, mark = "sync.plv", "phase-locking value", (0, 1), "sync.locked"
        elif "recovery_time" in header:
            key, label, lim, mark = "recovery_time", "recovery time (s)", (None, None), None
        else:
            key, label, lim, mark = "speed", "speed (m/s)", (None, None), None
        figures.outcome_map(records, columns[0], columns[1], key, out_dir / "map.png", sw.name, label, *lim, mark)
        return "map.png"
    if len(columns) == 3:
        figures.survival_map(records, columns[0], columns[1], columns[2], out_dir / "map.png", sw.name)
        return "map.png"
    if len(columns) == 1:  # the first figure whose column the rows have
        for column, draw, name in (("sync.relative_phase_deg", figures.sync_profile, "sync_profile.png"),
                                   ("lyapunov_per_s", figures.dynamics_profile, "dynamics.png"),
                                   ("steps_after", figures.recovery_plot, "recovery.png"),
                                   ("speed", figures.sweep_profile, "profile.png")):
            if column in header:
                draw(records, columns[0], out_dir / name, sw.name)
                return name
    return None


def _status_counts(records):
    """Runs by outcome: "ok" when every walker is, else the first walker's trouble by name."""
    out = {}
    for r in records:
        bad = [(k.removesuffix("status").rstrip(".") or "walker", r[k]) for k in r
               if k.endswith("status") and r[k] != "ok"]
        key = "ok" if not bad else f"{bad[0][1]} ({bad[0][0]})"
        out[key] = out.get(key, 0) + 1
    return out


