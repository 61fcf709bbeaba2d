"""Rerun recordings of a run: every walker on one ``sim_time`` timeline, logged in bulk with
``send_columns``, with a default blueprint stored in the file.

Entity layout (y is negated in the 2-D world view, whose y axis points down):
  world/terrain                       static floor line
  world/<walker>/trunk, right_leg, left_leg, contacts
  signals/<walker>/joint_angles       x5, x8, x11, x14, right knee, left knee (rad)
  signals/<walker>/neural_output      y1..y12
  signals/<walker>/torques            Tr1..Tr6 (N·m)
  signals/<walker>/ground_forces      Fg1..Fg4 (N)
  signals/<walker>/u0                 tonic input applied to hip and knee/ankle neurons
  signals/coupling/<signal>           coupling signals, when present
  events/<walker>                     touchdowns and lift-offs (text log)
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from entrain.walkers.kinematics import coordinates, joints

RIGHT, LEFT = (220, 60, 40), (40, 90, 220)


def _flip(xy):
    out = np.array(xy, dtype=np.float64, copy=True)
    out[..., 1] *= -1.0
    return out


def _time(t):
    return [rr.TimeColumn("sim_time", duration=np.asarray(t, dtype=np.float64))]


def _series(rec, path, t, values, names):
    rec.log(path, rr.SeriesLines(names=names), static=True)
    rec.send_columns(path, indexes=_time(t), columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=np.float64)))


def blueprint(walker_names, coupling: bool) -> rrb.Blueprint:
    first = walker_names[0]
    plots = [rrb.TimeSeriesView(origin=f"/signals/{first}/joint_angles", name=f"{first}: joint angles"),
             rrb.TimeSeriesView(origin=f"/signals/{first}/neural_output", name=f"{first}: neural output")]
    if coupling:
        plots.append(rrb.TimeSeriesView(origin="/signals/coupling", name="coupling"))
    else:
        plots.append(rrb.TimeSeriesView(origin=f"/signals/{first}/u0", name=f"{first}: u0"))
    return rrb.Blueprint(
        rrb.Vertical(
            rrb.Spatial2DView(origin="/world", name="walkers"),
            rrb.Horizontal(*plots),
            rrb.Horizontal(rrb.TextLogView(origin="/events", name="gait events"),
                           rrb.TimeSeriesView(origin="/signals", contents=["/signals/*/u0"], name="u0 of all walkers")),
            row_shares=[3, 2, 1],
        ),
        collapse_panels=True,
    )


def coupling_series(signals: dict) -> dict:
    """Rerun series of a CoupledSystem's coupling signals: each walker's pulse input and u0
    adjustment against time."""
    out = {}
    for name, sig in signals.items():
        out[f"{name}/pulse"] = (sig[:, 0], sig[:, 1], [f"{name} pulse input"])
        out[f"{name}/u0_adjustment"] = (sig[:, 0], sig[:, 2], [f"{name} u0 adjustment"])
    return out


def write_recording(path: Path, name: str, runs, terrain, coupling_signals: dict | None = None) -> None:
    """Write ``path`` (.rrd) atomically. runs: list of (walker name, Trajectory)."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp-{os.getpid()}.rrd")
    rec = rr.RecordingStream("entrain", recording_id=name)
    rec.save(tmp, default_blueprint=blueprint([n for n, _ in runs], bool(coupling_signals)))
    try:
        xs = np.concatenate([tr.q[:, 0] for _, tr in runs if len(tr.t)] or [np.zeros(1)])
        floor_x = np.arange(xs.min() - 2.0, xs.max() + 3.0, 0.05)
        rec.log("world/terrain", rr.LineStrips2D([_flip(np.c_[floor_x, terrain.height(floor_x)])],
                                                 colors=[(120, 120, 120)]), static=True)
        for wname, tr in runs:
            if not len(tr.t):
                continue
            _log_walker(rec, wname, tr)
        for sig, (t, values, names) in (coupling_signals or {}).items():
            _series(rec, f"signals/coupling/{sig}", t, values, names)
        rec.flush()
    finally:
        rec.disconnect()
    os.replace(tmp, path)


def _log_walker(rec, wname, tr):
    t = tr.t
    x = coordinates(tr.q, tr.params.body)
    jp = joints(tr.q, tr.params.body)
    hip = jp[:, 0]
    legs = {"right": jp[:, [0, 1, 2]], "left": jp[:, [0, 3, 4]]}  # hip -> knee -> ankle
    idx = _time(t)
    for side, color in (("right", RIGHT), ("left", LEFT)):
        rec.log(f"world/{wname}/{side}_leg", rr.LineStrips2D.from_fields(colors=[color], radii=[0.02]), static=True)
        rec.send_columns(f"world/{wname}/{side}_leg", indexes=idx,
                         columns=rr.LineStrips2D.columns(strips=_flip(legs[side])))
    rec.log(f"world/{wname}/trunk", rr.Points2D.from_fields(radii=[0.06], colors=[(30, 30, 30)],
                                                            labels=[wname], show_labels=[True]), static=True)
    rec.send_columns(f"world/{wname}/trunk", indexes=idx, columns=rr.Points2D.columns(positions=_flip(hip)))
    ankles = jp[:, [2, 4]].reshape(-1, 2)
    down = tr.contact.reshape(-1)
    colors = np.where(down[:, None], np.array([[30, 200, 60, 255]]), np.array([[160, 160, 160, 120]])).astype(np.uint8)
    radii = np.where(down, 0.05, 0.025).astype(np.float32)
    rec.send_columns(f"world/{wname}/contacts", indexes=idx,
                     columns=rr.Points2D.columns(positions=_flip(ankles), colors=colors, radii=radii).partition([2] * len(t)))
    angles = np.c_[x[:, [4, 7, 10, 13]], x[:, 4] - x[:, 10], x[:, 7] - x[:, 13]]
    _series(rec, f"signals/{wname}/joint_angles", t, angles,
            ["x5 right thigh", "x8 left thigh", "x11 right shank", "x14 left shank", "right knee", "left knee"])
    _series(rec, f"signals/{wname}/neural_output", t, tr.neural_output, [f"y{i}" for i in range(1, 13)])
    _series(rec, f"signals/{wname}/torques", t, tr.torques, [f"Tr{i}" for i in range(1, 7)])
    _series(rec, f"signals/{wname}/ground_forces", t, tr.ground_forces, ["Fg1 right x", "Fg2 right y", "Fg3 left x", "Fg4 left y"])
    _series(rec, f"signals/{wname}/u0", t, tr.drive[:, [0, 4]], [f"{wname} u0 hip", f"{wname} u0 knee/ankle"])
    ev = tr.event_rows
    if len(ev):
        text = [f"{'right' if f == 0 else 'left'} {'touchdown' if k == 1 else 'lift-off'} at x = {ax:.3f} m"
                for f, k, ax in zip(ev[:, 1], ev[:, 2], ev[:, 3])]
        rec.send_columns(f"events/{wname}", indexes=_time(ev[:, 0]), columns=rr.TextLog.columns(text=text))
