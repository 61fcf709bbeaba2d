"""Figures: stick-figure strips like the paper's Fig. 3, joint-angle and
neural-activity traces. Each function writes one PNG atomically and returns its path.
They draw on matplotlib ``Figure`` objects, never pyplot: importing or drawing changes no global
backend or state (a notebook's inline figures keep working). Colours are ``recording.palette``'s,
the Rerun views' own: walker k (and the pair ending with it) and the right hip are the same
colour here and in the viewer. A legend naming more than a few series sits outside the axes."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from entrain.recording.files import save_figure
from entrain.recording import palette
from entrain.walkers.kinematics import coordinates, joints

RIGHT, LEFT = palette.hex_color(palette.RIGHT[0]), palette.hex_color(palette.LEFT[0])  # the legs

# units of the parameters sweeps vary, by the last part of their column name
_UNITS = {"wavelength": "m", "amplitude": "m", "height": "m", "width": "m", "grade": "rise/run", "latency": "s",
          "force_x": "N", "onset_phase": "fraction of a stride", "spread": "rad", "kg": "N/m", "bg": "N·s/m",
          "tau_knee_ankle": "s", "tau_prime_knee_ankle": "s", "tau_hip": "s", "tau_prime_hip": "s",
          "leg_scale_b": "× published leg lengths", "frequency": "Hz", "pulse_amplitude": "units of u",
          "level": "drive_sd; neural_sd 0.2 ×, motor_sd 2 × it", "coupling_strength": "× pulse 1.5 and kx 6/m", "l1": "m", "l2": "m",
          "delay": "s after the push's gait event", "entry": "m"}


def axis_label(key: str) -> str:
    """A sweep column as an axis label, with its unit where known: "terrain.wavelength (m)"."""
    unit = _UNITS.get(key.rsplit(".", 1)[-1])
    return f"{key} ({unit})" if unit else key


def draw_sticks(ax, tr, t_from, t_to, every=0.1, y_offset=0.0, terrain=None, alpha=0.8):
    """Stick figures of one walker every ``every`` seconds in [t_from, t_to], at their positions."""
    times = np.arange(t_from, t_to + 1e-9, every)
    times = times[times <= tr.t[-1] + 1e-9]
    if not len(times):
        return
    idx = np.array([tr.sample_at(t) for t in times])
    hip, kr, ar, kl, al = np.moveaxis(joints(tr.q[idx], tr.params.body), -2, 0)
    off = np.array([0.0, y_offset])
    for i in range(len(idx)):
        for knee, ank, c in ((kl, al, LEFT), (kr, ar, RIGHT)):
            pts = np.array([hip[i], knee[i], ank[i]]) + off
            ax.plot(pts[:, 0], pts[:, 1], color=c, lw=1.0, alpha=alpha)
    ax.plot(hip[:, 0], hip[:, 1] + y_offset, "k.", ms=3)
    if terrain is not None:
        xs = np.linspace(min(al[:, 0].min(), ar[:, 0].min()) - 0.3, max(al[:, 0].max(), ar[:, 0].max()) + 0.3, 200)
        ax.plot(xs, terrain.height(xs) + y_offset, color="0.4", lw=1)


def stick_strip(runs, path, t_from, t_to, every=0.1, terrain=None, title=""):
    """One row of stick figures per walker (runs: list of (name, Trajectory))."""
    n = len(runs)
    fig = Figure(figsize=(12, 2.2 * n + 0.4))
    axes = fig.subplots(n, 1, squeeze=False, sharex=True)
    for ax, (name, tr) in zip(axes[:, 0], runs):
        draw_sticks(ax, tr, t_from, t_to, every, terrain=terrain)
        ax.set_aspect("equal")
        ax.set_ylabel(f"{name}\ny (m)")
        ax.set_title(f"{name}: {tr.status}" + (f" at {tr.fall_time:.2f} s" if tr.fall_time else ""), fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("x (m)    (red: right leg, blue: left leg, dots: hip)")
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def _walker_hex(k: int) -> str:
    return palette.hex_color(palette.walker_color(k))


def _legend_outside(ax, **kw):
    """The legend right of the axes, where it covers no data."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def traces(name, tr, path, t_from=None, t_to=None):
    """Joint angles, the neurons of each joint and the vertical ground forces against time
    for one walker, in the Rerun walker tab's colours (palette)."""
    t = tr.t
    t_from = t[0] if t_from is None else t_from
    t_to = t[-1] if t_to is None else t_to
    m = (t >= t_from) & (t <= t_to)
    x = coordinates(tr.q[m], tr.params.body)
    fig = Figure(figsize=(11, 11))
    axes = fig.subplots(5, 1, sharex=True)
    ax = axes[0]
    angles = dict(palette.JOINT_ANGLES)
    ax.plot(t[m], x[:, 4] - np.pi / 2, color=palette.hex_color(angles["R thigh x5"]), label="R thigh x5 − π/2")
    ax.plot(t[m], x[:, 7] - np.pi / 2, color=palette.hex_color(angles["L thigh x8"]), label="L thigh x8 − π/2")
    ax.plot(t[m], x[:, 4] - x[:, 10], color=palette.hex_color(angles["R knee x5−x11"]), label="R knee x5 − x11")
    ax.plot(t[m], x[:, 7] - x[:, 13], color=palette.hex_color(angles["L knee x8−x14"]), label="L knee x8 − x14")
    ax.set_ylabel("angle (rad)")
    _legend_outside(ax)
    y = tr.neural_output[m]
    for k, joint in enumerate(palette.NEURON_JOINTS):
        ax = axes[1 + k]
        for c in range(4 * k, 4 * k + 4):
            label, color = palette.NEURONS[c]
            ax.plot(t[m], y[:, c], lw=0.9, color=palette.hex_color(color), label=label)
        ax.set_ylabel(f"{joint} neurons\ny{4 * k + 1}..y{4 * k + 4}", fontsize=8)
        _legend_outside(ax)
    ax = axes[4]
    forces = dict(palette.GROUND_FORCES)
    ax.plot(t[m], tr.ground_forces[m, 1], color=palette.hex_color(forces["R vertical Fg2"]), label="R vertical Fg2")
    ax.plot(t[m], tr.ground_forces[m, 3], color=palette.hex_color(forces["L vertical Fg4"]), label="L vertical Fg4")
    ax.set_ylabel("ground force (N)")
    ax.set_xlabel("time (s)")
    _legend_outside(ax)
    fig.suptitle(f"{name}: joint angles, neural activity, ground forces")
    return save_figure(fig, path)


def sync_plot(runs, path, coupling_start=None, title=""):
    """Each neighbour pair's position difference and relative phase, and every walker's stride
    period, over time: the Rerun synchrony tab's series, in its colours (a pair in the colour
    of its later walker)."""
    from . import gait, sync

    fig = Figure(figsize=(12, 8))
    axes = fig.subplots(3, 1, sharex=True)
    names = [name for name, _ in runs]
    for k, (name, tr) in enumerate(runs):
        s = gait.strides(tr, 0)
        axes[1].plot(s[:, 0], s[:, 1], ".-", color=_walker_hex(k), label=name)
    for k in range(1, len(runs)):
        (na, ta), (nb, tb) = runs[k - 1], runs[k]
        n = min(len(ta.t), len(tb.t))
        axes[0].plot(tb.t[:n], tb.q[:n, 0] - ta.q[:n, 0], color=_walker_hex(k), label=f"Δx {nb} − {na}")
        t, ph = sync.relative_phase(ta, tb)
        axes[2].plot(t, ph, "o", ms=3, color=_walker_hex(k), label=f"phase of {nb} in {na}'s stride")
    axes[0].axhline(0, color="0.6", lw=0.8)
    axes[0].set_ylabel("Δx (m)")
    axes[1].set_ylabel("stride period (s)")
    axes[2].set_ylabel("relative phase (deg)")
    axes[2].set_ylim(-180, 180)
    axes[2].set_yticks([-180, -90, 0, 90, 180])
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        if coupling_start is not None:
            ax.axvline(coupling_start, color="k", ls="--", lw=0.8)
        _legend_outside(ax, ncol=1 if len(names) <= 12 else 2)
    fig.suptitle(title + ("  (dashed: coupling on)" if coupling_start is not None else ""))
    return save_figure(fig, path)


def floor_plot(t, displacement, acceleration, phases, names, path, title=""):
    """A moving floor over the run: its displacement (mm) and acceleration (m/s²) at one
    point, and each walker's phase to it at its steps (deg; points in the walker's colour).
    phases: {walker: (times, degrees)}; names: the walkers in the scenario's order."""
    fig = Figure(figsize=(12, 7.5))
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 1.4]})
    axes[0].plot(t, 1000.0 * np.asarray(displacement), color=palette.hex_color(palette.DECK), lw=0.6)
    axes[0].set_ylabel("displacement (mm, up +)")
    axes[1].plot(t, acceleration, color=palette.hex_color(palette.DECK), lw=0.6)
    axes[1].set_ylabel("acceleration (m/s²)")
    for name, (te, psi) in phases.items():
        k = names.index(name) if name in names else 0
        axes[2].plot(te, psi, "o", ms=2.5, color=_walker_hex(k), label=name)
    axes[2].set_ylim(-180, 180)
    axes[2].set_yticks([-180, -90, 0, 90, 180])
    axes[2].set_ylabel("phase of the steps\nto the floor (deg)")
    axes[2].set_xlabel("time (s)")
    _legend_outside(axes[2], ncol=1 if len(phases) <= 10 else 2, markerscale=2)
    fig.suptitle(title)
    return save_figure(fig, path)


def _edges(v):
    """Cell edges around grid values (midpoints inside, half a spacing outside)."""
    v = np.asarray(v, dtype=float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.r_[v[0] - (mid[0] - v[0]), mid, v[-1] + (v[-1] - mid[-1])]


_MARKS = {  # how a true mark column is drawn on a map, strongest first
    "sync.in_step": (dict(marker="o", color="white", mec="k", ms=7, ls="none"), "in step (|φ| ≤ 30°, |Δx| ≤ 0.2 m)"),
    "sync.locked": (dict(marker="o", mfc="none", mec="white", mew=1.5, ms=7, ls="none"),
                    "1:1 locked, not in step (another phase, or apart)"),
}


def outcome_map(records, xkey, ykey, value_key, path, title="", label=None, vmin=None, vmax=None,
                mark_key=None):
    """A two-parameter sweep as a map: colour = ``value_key``, a cross where a walker fell, a
    marker where a ``mark_key`` column is true. ``mark_key`` is one column or several, strongest
    first (e.g. ``("sync.in_step", "sync.locked")``: each cell shows the first that holds)."""
    marks = [] if mark_key is None else [mark_key] if isinstance(mark_key, str) else list(mark_key)
    xs = sorted({float(r[xkey]) for r in records})
    ys = sorted({float(r[ykey]) for r in records})
    grid = np.full((len(ys), len(xs)), np.nan)
    fig = Figure(figsize=(7.5, 5.5))
    ax = fig.subplots()
    if len(xs) > 1 and xs[0] > 0 and xs[-1] / xs[0] >= 8:
        edges_x = np.exp(_edges(np.log(xs)))
    else:
        edges_x = _edges(xs)
    if len(ys) > 1 and ys[0] > 0 and ys[-1] / ys[0] >= 8:
        edges_y = np.exp(_edges(np.log(ys)))
    else:
        edges_y = _edges(ys)
    for r in records:
        i, j = ys.index(float(r[ykey])), xs.index(float(r[xkey]))
        grid[i, j] = float(r[value_key]) if r[value_key] not in ("", None) else np.nan
    im = ax.pcolormesh(edges_x, edges_y, grid, vmin=vmin, vmax=vmax, cmap="viridis")
    fig.colorbar(im, ax=ax, label=label or value_key)
    shown = set()
    for r in records:
        x, y = float(r[xkey]), float(r[ykey])
        if any(r[k] != "ok" for k in r if k.endswith("status")):
            ax.plot(x, y, "x", color="red", ms=8, mew=2, label=None if "fell" in shown else "fell")
            shown.add("fell")
            continue
        for k in marks:
            if str(r.get(k)) == "True":
                style, text = _MARKS.get(k, (dict(marker="o", color="white", mec="k", ms=5, ls="none"), k))
                ax.plot(x, y, **style, label=None if k in shown else text)
                shown.add(k)
                break
    for vals, setter in ((xs, ax.set_xscale), (ys, ax.set_yscale)):
        if len(vals) > 1 and vals[0] > 0 and vals[-1] / vals[0] >= 8:  # wide positive range: log
            setter("log")
    ax.set_xlabel(axis_label(xkey))
    ax.set_ylabel(axis_label(ykey))
    ax.set_title(title)
    if shown:  # below the axes, where it hides no cell
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3,
                  facecolor="0.55", framealpha=1.0)
    return save_figure(fig, path)


def survival_map(records, xkey, ykey, over, path, title=""):
    """Fraction of runs that did not fall, over two axes, pooling the third (e.g. seeds)."""
    pooled = {}
    for r in records:
        key = (float(r[xkey]), float(r[ykey]))
        pooled.setdefault(key, []).append(all(r[k] == "ok" for k in r if k.endswith("status")))
    rows = [{xkey: x, ykey: y, "survived": float(np.mean(v)), "status": "ok"} for (x, y), v in pooled.items()]
    n = max(len(v) for v in pooled.values())
    return outcome_map(rows, xkey, ykey, "survived", path, f"{title}: fraction of {n} runs ({over}) that did not fall",
                       "fraction survived", 0.0, 1.0)


def sweep_profile(records, xkey, path, title=""):
    """A one-parameter sweep: speed, stride length and period against it; falls marked."""
    ok = [r for r in records if r.get("status") == "ok" and r.get("speed") not in ("", None)]
    fell = [float(r[xkey]) for r in records if r.get("status") in ("fell", "diverged")]
    fig = Figure(figsize=(7, 8))
    axes = fig.subplots(3, 1, sharex=True)
    x = [float(r[xkey]) for r in ok]
    for ax, key, lab in zip(axes, ("speed", "stride_length", "stride_period"),
                            ("speed (m/s)", "stride length (m)", "stride period (s)")):
        ax.plot(x, [float(r[key]) for r in ok], "o-", ms=4)
        for xf in fell:
            ax.axvline(xf, color="red", lw=0.8, ls=":")
        ax.set_ylabel(lab)
    axes[-1].set_xlabel(axis_label(xkey) + ("  (red dotted: fell)" if fell else ""))
    fig.suptitle(title)
    return save_figure(fig, path)


def sync_profile(records, xkey, path, title=""):
    """A one-parameter sweep of a pair: the locked relative phase (b's touchdowns within a's
    strides, 0° = in step) and the largest late |Δx| against the parameter; filled = locked."""
    fig = Figure(figsize=(8, 6))
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for r in records:
        if r.get("sync.relative_phase_deg") in ("", None):
            continue
        x, locked = float(r[xkey]), r.get("sync.locked") is True
        style = dict(color="#285ad2", mfc="#285ad2" if locked else "white")
        ax.plot(x, float(r["sync.relative_phase_deg"]), "o", **style)
        ax2.plot(x, float(r["sync.dx_max_late"]), "o", ms=4, **style)
    from .sync import ABREAST_DX, IN_STEP_PHASE

    ax.axhspan(-IN_STEP_PHASE, IN_STEP_PHASE, color="0.9", zorder=0)
    ax2.axhspan(0.0, ABREAST_DX, color="0.9", zorder=0)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylim(-180, 180)
    ax.set_yticks(range(-180, 181, 60))
    ax.set_ylabel("relative phase (deg, 0 = in step)")
    ax2.set_ylabel("late |Δx| max (m)")
    ax2.set_xlabel(axis_label(xkey))
    ax.set_title(title + f"  (filled: 1:1 locked; grey: in step, |φ| ≤ {IN_STEP_PHASE:g}°, |Δx| ≤ {ABREAST_DX:g} m)",
                 fontsize=10)
    return save_figure(fig, path)


def dynamics_profile(records, xkey, path, title="", zero_band=0.05):
    """A one-parameter sweep classified by the three signals: the Lyapunov exponent against the
    parameter, each point marked by its class (the period written above periodic ones), with
    the band counted as zero; below, the mean stride length."""
    colors = {"periodic": "#285ad2", "quasi-periodic": "#2a9d3a", "chaotic": "#d23c28"}
    rows = [r for r in records if r.get("status") == "ok" and r.get("lyapunov_per_s") not in ("", None)]
    fig = Figure(figsize=(8, 6))
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.axhspan(-zero_band, zero_band, color="0.9", zorder=0)
    ax.axhline(0.0, color="0.5", lw=0.6)
    seen = set()
    for r in rows:
        x, lam, cls = float(r[xkey]), float(r["lyapunov_per_s"]), r["gait_class"]
        kind = "periodic" if cls.startswith("period-") else cls
        ax.plot(x, lam, "o", color=colors.get(kind, "k"), label=None if kind in seen else kind)
        seen.add(kind)
        if kind == "periodic":
            ax.annotate(cls.removeprefix("period-"), (x, lam), textcoords="offset points", xytext=(0, 6),
                        ha="center", fontsize=8)
        if r.get("stride_length") not in ("", None):
            ax2.plot(x, float(r["stride_length"]), "o", color=colors.get(kind, "k"), ms=4)
    for r in records:
        if r.get("status") in ("fell", "diverged"):
            for a in (ax, ax2):
                a.axvline(float(r[xkey]), color="k", lw=0.6, ls=":")
    ax.set_ylabel("Lyapunov exponent (1/s)")
    ax2.set_ylabel("stride length (m)")
    ax2.set_xlabel(axis_label(xkey))
    if seen:
        ax.legend(fontsize=8)
    ax.set_title(title + f"  (grey: |exponent| < {zero_band}/s; numbers: period in strides)")
    return save_figure(fig, path)


def recovery_plot(records, xkey, path, title="", tol=0.05):
    """Step length after the push (relative to the steady step) against step number, one line
    per run coloured by the swept value; a run that fell ends in a cross. The ±tol band is the
    recovery criterion."""
    fig = Figure(figsize=(8, 5))
    ax = fig.subplots()
    runs = [r for r in records if r.get("steps_after")]
    values = [float(r[xkey]) for r in runs]
    cmap = matplotlib.colormaps["viridis"]
    lo, hi = (min(values), max(values)) if values else (0.0, 1.0)
    for r, v in zip(runs, values):
        rel = list(r["steps_after"])
        n = np.arange(1, len(rel) + 1)
        color = cmap((v - lo) / (hi - lo) if hi > lo else 0.5)
        fell = r.get("status") != "ok"
        ax.plot(n, rel, "-" if not fell else "--", color=color, lw=1.2,
                label=f"{xkey} {v:g}" + (" (fell)" if fell else ""))
        if fell:
            ax.plot(n[-1], rel[-1], "x", color="red", ms=9, mew=2)
    ax.axhspan(1 - tol, 1 + tol, color="0.9", zorder=0)
    ax.axhline(1.0, color="0.5", lw=0.6)
    ax.set_xlabel("step after the push")
    ax.set_ylabel("step length / steady step length")
    if runs:
        ax.legend(fontsize=7, ncol=2)
    ax.set_title(title + (f"  (grey: ±{tol:.0%}, the recovery band)" if title else ""))
    return save_figure(fig, path)


def phase_portraits(name, tr, path, t_from, t_to):
    """Limit cycle of body and nervous system over [t_from, t_to]: thigh angle against its rate,
    knee angle against thigh angle, and the hip neurons' u1 against u3 (paper Fig. 5 / 10)."""
    m = (tr.t >= t_from) & (tr.t <= t_to)
    q, qd, u = tr.q[m], tr.qd[m], tr.u[m]
    fig = Figure(figsize=(13, 4))
    axes = fig.subplots(1, 3)
    axes[0].plot(q[:, 2] - np.pi / 2, qd[:, 2], color=RIGHT, lw=0.8, label="right")
    axes[0].plot(q[:, 3] - np.pi / 2, qd[:, 3], color=LEFT, lw=0.8, label="left")
    axes[0].set_xlabel("thigh angle − π/2 (rad)")
    axes[0].set_ylabel("thigh angular rate (rad/s)")
    axes[0].legend(fontsize=7)
    axes[1].plot(q[:, 2] - np.pi / 2, q[:, 2] - q[:, 4], color=RIGHT, lw=0.8)
    axes[1].plot(q[:, 3] - np.pi / 2, q[:, 3] - q[:, 5], color=LEFT, lw=0.8)
    axes[1].set_xlabel("thigh angle − π/2 (rad)")
    axes[1].set_ylabel("knee angle x5 − x11 (rad)")
    axes[2].plot(u[:, 0], u[:, 2], color="0.2", lw=0.8)
    axes[2].set_xlabel("u1 (right hip flexor)")
    axes[2].set_ylabel("u3 (left hip flexor)")
    fig.suptitle(f"{name}: limit cycle, t = {t_from:.0f}–{t_to:.0f} s")
    fig.tight_layout()
    return save_figure(fig, path)


def convergence(name, tr, path):
    """Step length and step time against step number from the start (how fast the gait
    settles onto its limit cycle)."""
    from . import gait

    st = gait.steps(tr)
    fig = Figure(figsize=(8, 5))
    axes = fig.subplots(2, 1, sharex=True)
    n = np.arange(1, len(st) + 1)
    for foot, c in ((0, RIGHT), (1, LEFT)):
        sel = st[:, 1] == foot
        axes[0].plot(n[sel], st[sel, 3], "o-", color=c, ms=3, label="right foot lands" if foot == 0 else "left foot lands")
        axes[1].plot(n[sel], st[sel, 2], "o-", color=c, ms=3)
    axes[0].set_ylabel("step length (m)")
    axes[1].set_ylabel("step time (s)")
    axes[1].set_xlabel("step number")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{name}: steps from the start")
    return save_figure(fig, path)


def return_map(name, obs, path, title="", terrain=None):
    """Stride-to-stride return map L(n+1) against L(n), the right thigh's angle and rate at
    each touchdown, and on a periodic ``terrain`` L against the floor phase at touchdown (obs
    from analysis.chaos.stride_observables)."""
    periodic = terrain is not None and terrain.period is not None
    fig = Figure(figsize=(16 if periodic else 11, 4.5))
    axes = fig.subplots(1, 3 if periodic else 2)
    if periodic:
        phase = terrain.phase(obs[:, 6])
        axes[2].plot(phase, obs[:, 1], ".", ms=4, color=LEFT)
        axes[2].set_xlabel("floor phase at touchdown (wavelengths)")
        axes[2].set_ylabel("stride length (m)")
    L = obs[:, 1]
    axes[0].plot(L[:-1], L[1:], ".", ms=4)
    axes[0].set_xlabel("stride length L(n) (m)")
    axes[0].set_ylabel("L(n+1) (m)")
    axes[1].plot(obs[:, 4] - np.pi / 2, obs[:, 5], ".", ms=4, color=RIGHT)
    axes[1].set_xlabel("right thigh angle − π/2 at touchdown (rad)")
    axes[1].set_ylabel("its rate (rad/s)")
    for ax in axes:
        ax.ticklabel_format(useOffset=False)
    fig.suptitle(title or f"{name}: return map over {len(L)} strides")
    fig.tight_layout()
    return save_figure(fig, path)


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and bool(np.isfinite(float(v)))


def cohort_profile(records, xkey, ykeys, path, title="", references=None, labels=None, members_only=False):
    """A cohort against one parameter: each member a small dot, the cohort's mean ± SD a line
    with bars, one panel per key that has values; ``members_only`` (x is the member number): the
    cohort's mean ± SD as a band instead. ``references``: key -> (mean, sd, label), a band of what
    people show. Members without a value (fell, too few strides) are counted in the legend."""
    references, labels = references or {}, labels or {}
    ykeys = [k for k in ykeys if any(_finite(r.get(k)) for r in records)]
    if not ykeys:
        return None
    fig = Figure(figsize=(7, 2.4 * len(ykeys) + 0.8), layout="constrained")
    axes = fig.subplots(len(ykeys), 1, sharex=True, squeeze=False)[:, 0]
    xs = sorted({float(r[xkey]) for r in records if _finite(r.get(xkey))})
    for ax, key in zip(axes, ykeys):
        at = {x: [float(r[key]) for r in records if _finite(r.get(xkey)) and float(r[xkey]) == x and _finite(r.get(key))]
              for x in xs}
        missing = sum(1 for r in records if not _finite(r.get(key)))
        note = f" ({missing} without a value)" if missing else ""
        for x, vals in at.items():
            ax.plot([x] * len(vals), vals, ".", color="0.45", ms=5, zorder=2)
        ax.plot([], [], ".", color="0.45", label="one member")
        if members_only:
            vals = [v for vs in at.values() for v in vs]
            m, sd = float(np.mean(vals)), (float(np.std(vals, ddof=1)) if len(vals) > 1 else 0.0)
            ax.axhline(m, color=RIGHT, lw=1.5, label=f"cohort mean ± SD: {m:.3g} ± {sd:.2g}{note}")
            ax.axhspan(m - sd, m + sd, color=RIGHT, alpha=0.12)
        else:
            means = [np.mean(v) if v else np.nan for v in at.values()]
            sds = [np.std(v, ddof=1) if len(v) > 1 else 0.0 for v in at.values()]
            ax.errorbar(xs, means, yerr=sds, fmt="o-", color=RIGHT, capsize=3, zorder=3, label="cohort mean ± SD" + note)
        if key in references:
            m, sd, lab = references[key]
            ax.axhspan(m - sd, m + sd, color=LEFT, alpha=0.15, zorder=0, label=lab)
            ax.axhline(m, color=LEFT, lw=1, zorder=0)
        ax.set_ylabel(labels.get(key, key))
        ax.legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("member" if members_only else axis_label(xkey))
    fig.suptitle(title)
    return save_figure(fig, path)
