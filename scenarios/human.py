"""The human synchronization studies (docs/studies/human.md): what people show, and the same
figures computed from the rows of entrain's cohort sweeps, side by side.

The people's figures are cited where they come from. Calibration (study 1) sets the noise from
solo stride statistics; every other figure is a prediction of the calibrated model, not fitted
to it (the coupling's strength is an axis of each study, since the coupling of people is not
known: a figure that matches at one strength and not at another is reported as such).
"""

from __future__ import annotations

import math

import numpy as np

# --- what people show ---------------------------------------------------------------------------
HUMAN = {
    # PhysioNet's tutorial on fractal gait dynamics (Hausdorff, Goldberger et al.): a healthy young
    # man's 9-minute walk, DFA alpha 0.83 (0.50 shuffled); stride-time CV "only 4%" in that example
    "solo_alpha": 0.83,
    "solo_alpha_range": (0.75, 1.0),
    "solo_cv_range": (0.01, 0.04),
    # Nessler, Heredia, Bélair & Milton, PLOS ONE 2017, e0169924 (abstract): 31 subjects
    "platform_percent": (78.6, 8.3),
    "side_by_side_percent": (59.2, 17.4),
    "platform_bout_steps": 11.85,
    # Symmetry 2021, 13(4):555 (abstract): 25 people on an oscillating treadmill, 2 cm at their step frequency
    "platform_walked_amplitude": 0.02,
    "side_by_side_bout_steps": 5.18,
    # Nessler et al., Gait & Posture 2010 (abstract): 6 of 20 pairs synchronized > 99% of the trial
    "pairs_above_99": (6, 20),
    # Zivotofsky & Hausdorff 2007 (J NeuroEng Rehab 4:28): couples overground synchronized in almost
    # half the trials, in phase and also anti-phase
    "overground_share": 0.5,
}


def _num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v)) else None


def _values(rows, col):
    return [v for v in (_num(r.get(col)) for r in rows) if v is not None]


def _mean_sd(vals):
    if not vals:
        return None, None
    return float(np.mean(vals)), (float(np.std(vals, ddof=1)) if len(vals) > 1 else None)


def _by(rows, axis):
    out: dict = {}
    for r in rows:
        out.setdefault(r.get(axis), []).append(r)
    return dict(sorted(out.items(), key=lambda kv: (kv[0] is None, kv[0])))


def _col(rows, walker, key):
    """A walker's column: ``walker.key`` in a pair's rows, ``key`` in a single walker's."""
    return f"{walker}.{key}" if rows and f"{walker}.{key}" in rows[0] else key


def calibration(rows, walker="a") -> list[dict]:
    """Per noise level: members, fallen, stride-time CV and DFA alpha (mean, SD) of those that walked."""
    out = []
    for level, rs in _by(rows, "level").items():
        ok = [r for r in rs if r.get(_col(rows, walker, "status")) == "ok"]
        cv, cv_sd = _mean_sd(_values(ok, _col(rows, walker, "stride_time_cv")))
        alpha, alpha_sd = _mean_sd(_values(ok, _col(rows, walker, "dfa_alpha")))
        out.append({"level": level, "n": len(rs), "fell": len(rs) - len(ok), "cv": cv, "cv_sd": cv_sd,
                    "alpha": alpha, "alpha_sd": alpha_sd})
    return out


def synchronization(rows, axis, prefix="sync") -> list[dict]:
    """Per value of ``axis``: members, the percentage of steps synchronized (mean, SD), the mean
    bout length (mean over members with bouts), members above 99%, in- and anti-phase shares."""
    out = []
    for value, rs in _by(rows, axis).items():
        pct = _values(rs, f"{prefix}.percent_synchronized")
        bouts = [v for v in _values(rs, f"{prefix}.mean_bout_steps") if v > 0]
        m, sd = _mean_sd(pct)
        entry = {axis: value, "n": len(rs), "n_measured": len(pct), "percent": m, "percent_sd": sd,
                 "above_99": sum(1 for v in pct if v > 99.0), "bout_steps": _mean_sd(bouts)[0],
                 "fell": sum(1 for r in rs if any(r.get(k) not in (None, "ok") for k in r
                                                 if k == "status" or k.endswith(".status")))}
        if prefix == "sync":
            entry["in_phase_share"] = _mean_sd(_values(rs, "sync.in_phase_share"))[0]
            entry["anti_phase_share"] = _mean_sd(_values(rs, "sync.anti_phase_share"))[0]
        out.append(entry)
    return out


def dynamics(rows, axis, walker) -> list[dict]:
    """Per value of ``axis``: DFA alpha and stride-time CV (mean, SD) of ``walker``, and how much
    of the time it was synchronized (its pair's per-step measure)."""
    out = []
    for value, rs in _by(rows, axis).items():
        ok = [r for r in rs if r.get(f"{walker}.status") == "ok"]
        alpha, alpha_sd = _mean_sd(_values(ok, f"{walker}.dfa_alpha"))
        cv, cv_sd = _mean_sd(_values(ok, f"{walker}.stride_time_cv"))
        pct = _mean_sd(_values(ok, "sync.percent_synchronized"))[0]
        out.append({axis: value, "n": len(rs), "fell": len(rs) - len(ok), "alpha": alpha, "alpha_sd": alpha_sd,
                    "cv": cv, "cv_sd": cv_sd, "percent": pct})
    return out


def fmt(v, spec=".2f", none="–"):
    """``v`` formatted by ``spec``, or ``none`` (a dash) when it is None."""
    return none if v is None else format(v, spec)


def pm(m, sd, spec=".1f"):
    """``m ± sd`` formatted by ``spec``: ``m`` alone without an SD, a dash without a mean."""
    return "–" if m is None else (f"{m:{spec}} ± {sd:{spec}}" if sd is not None else f"{m:{spec}}")


# --- the page's tables ------------------------------------------------------------------------
def calibration_table(rows) -> str:
    """The calibration's Markdown table: per noise level, walkers, falls, stride-time CV (%) and
    DFA α (mean ± SD), then the people's row."""
    lines = ["| noise level: drive_sd (neural_sd 0.2 ×, motor_sd 2 × it, N·m) | walkers | fell in 10 min | "
             "stride-time CV (%) | DFA α |",
             "|---|---|---|---|---|"]
    for c in calibration(rows):
        cv = pm(None if c["cv"] is None else 100 * c["cv"], None if c["cv_sd"] is None else 100 * c["cv_sd"], ".2f")
        lines.append(f"| {c['level']:g} | {c['n']} | {c['fell']} | {cv} | {pm(c['alpha'], c['alpha_sd'], '.2f')} |")
    lo, hi = HUMAN["solo_cv_range"]
    lines.append(f"| people | | | {100 * lo:.0f}–{100 * hi:.0f} | {HUMAN['solo_alpha']:.2f} "
                 f"({HUMAN['solo_alpha_range'][0]}–{HUMAN['solo_alpha_range'][1]}) |")
    return "\n".join(lines)


def sources_table(rows) -> str:
    """human_calibration_sources: per (drive_sd, neural_sd), as calibration_table."""
    lines = ["| drive_sd | neural_sd | walkers | fell in 10 min | stride-time CV (%) | DFA α |", "|---|---|---|---|---|---|"]
    for drive, rs in _by(rows, "drive_sd").items():
        for neural, group in _by(rs, "neural_sd").items():
            c = calibration([{**r, "level": 0} for r in group])[0]
            cv = pm(None if c["cv"] is None else 100 * c["cv"], None if c["cv_sd"] is None else 100 * c["cv_sd"], ".2f")
            lines.append(f"| {drive:g} | {neural:g} | {c['n']} | {c['fell']} | {cv} | {pm(c['alpha'], c['alpha_sd'], '.2f')} |")
    return "\n".join(lines)


def sync_table(rows, axis, label, human_percent, human_bout, prefix="sync", phases=True) -> str:
    """A study's Markdown table of synchronization: per value of ``axis`` (headed ``label``), members,
    % of steps synchronized, mean locked bout (steps), members above 99% and, with ``phases``, the
    in-phase / anti-phase shares of locked steps; then the people's row."""
    head = f"| {label} | members | % of steps synchronized | mean locked bout (steps) | > 99% of the trial |"
    rule = "|---|---|---|---|---|"
    if phases:
        head += " locked steps in phase / anti-phase |"
        rule += "---|"
    lines = [head, rule]
    for s in synchronization(rows, axis, prefix):
        fell = f" ({s['fell']} fell)" if s["fell"] else ""
        line = (f"| {s[axis]:g} | {s['n_measured']}{fell} | "
                f"{pm(s['percent'], s['percent_sd'])} | {fmt(s['bout_steps'], '.1f')} | {s['above_99']} of {s['n_measured']} |")
        if phases:
            line += f" {fmt(s.get('in_phase_share'), '.0%')} / {fmt(s.get('anti_phase_share'), '.0%')} |"
        lines.append(line)
    m, sd = human_percent
    line = f"| people | | {m} ± {sd} | {human_bout} |"
    line += f" {HUMAN['pairs_above_99'][0]} of {HUMAN['pairs_above_99'][1]} (Nessler 2010) |" if phases else " |"
    if phases:
        line += " in phase and anti-phase (Zivotofsky 2007) |"
    lines.append(line)
    return "\n".join(lines)


def dynamics_table(groups: list[tuple[str, dict]]) -> str:
    """groups: (condition, dynamics() entry)."""
    lines = ["| condition | walkers | fell | % synchronized | stride-time CV (%) | DFA α |", "|---|---|---|---|---|---|"]
    for name, d in groups:
        cv = pm(None if d["cv"] is None else 100 * d["cv"], None if d["cv_sd"] is None else 100 * d["cv_sd"], ".2f")
        lines.append(f"| {name} | {d['n']} | {d['fell']} | {fmt(d['percent'], '.0f')} | {cv} | "
                     f"{pm(d['alpha'], d['alpha_sd'], '.2f')} |")
    return "\n".join(lines)


# --- the reproduction report's rows: (what entrain measures, verdict, why) ---------------------
CALIBRATED_LEVEL = 0.5  # human_calibration's level whose noise every other study uses


def judge_calibration(rows):
    """The calibration's report row (text, verdict, reason): the calibrated level's stride-time CV
    and DFA α against the people's ranges."""
    at = {c["level"]: c for c in calibration(rows)}
    c, off = at.get(CALIBRATED_LEVEL), at.get(0.0)
    if c is None or c["cv"] is None:
        return "the calibrated level has no stride figures", "differs", "every walker fell"
    text = (f"calibrated noise (drive_sd {CALIBRATED_LEVEL}, neural_sd {0.2 * CALIBRATED_LEVEL:g}, motor_sd 1 N·m): "
            f"stride-time CV {100 * c['cv']:.2f}%, DFA α {pm(c['alpha'], c['alpha_sd'], '.2f')} "
            f"({c['n'] - c['fell']} of {c['n']} walkers, {c['fell']} fell)")
    if off is not None and off["cv"] is not None:
        text += f"; noise off: CV {100 * off['cv']:.3f}%, α {fmt(off['alpha'])}"
    lo, hi = HUMAN["solo_cv_range"]
    alo, ahi = HUMAN["solo_alpha_range"]
    ok = lo <= c["cv"] <= hi and c["alpha"] is not None and alo <= c["alpha"] <= ahi
    return text, "agrees" if ok else "partly", ("calibrated on these figures (this row sets the noise; it predicts "
                                                "nothing)" if ok else "the calibrated level misses the human range")


def _closest(entries, target):
    got = [e for e in entries if e["percent"] is not None]
    return min(got, key=lambda e: abs(e["percent"] - target)) if got else None


def judge_side_by_side(rows):
    """The side-by-side study's report row (text, verdict, reason): each pulse amplitude's
    synchrony; judged on % of steps synchronized and bout length at the amplitude closest to the people's %."""
    entries = synchronization(rows, "pulse_amplitude")
    parts = [f"pulse {e['pulse_amplitude']:g}: {pm(e['percent'], e['percent_sd'])}% of steps synchronized, bouts "
             f"{fmt(e['bout_steps'], '.1f')} steps, {e['above_99']}/{e['n_measured']} pairs > 99%, locked steps "
             f"{fmt(e['in_phase_share'], '.0%')} in phase / {fmt(e['anti_phase_share'], '.0%')} anti-phase"
             for e in entries]
    m, sd = HUMAN["side_by_side_percent"]
    best = _closest(entries, m)
    if best is None:
        return "; ".join(parts) or "no pair measured", "differs", "no pair walked the window"
    bout_ok = _near(best["bout_steps"], HUMAN["side_by_side_bout_steps"])
    pct_ok = abs(best["percent"] - m) <= sd
    verdict = "agrees" if pct_ok and bout_ok else "partly" if pct_ok or bout_ok else "differs"
    reason = (f"people: {m} ± {sd}%, bouts {HUMAN['side_by_side_bout_steps']} steps, "
              f"{HUMAN['pairs_above_99'][0]}/{HUMAN['pairs_above_99'][1]} pairs > 99%; the strength closest in % "
              f"(pulse {best['pulse_amplitude']:g}) gives bouts of {fmt(best['bout_steps'], '.1f')} steps")
    return "; ".join(parts), verdict, reason


def judge_platform(rows, side_rows=None):
    """The platform study's report row (text, verdict, reason): each floor amplitude's % of steps
    synchronized and bouts; judged on both at the amplitude closest to the people's %."""
    entries = synchronization(rows, "amplitude", prefix="floor")
    parts = [f"{100 * e['amplitude']:g} cm: {pm(e['percent'], e['percent_sd'])}% of steps synchronized, bouts "
             f"{fmt(e['bout_steps'], '.1f')} steps" + (f" ({e['fell']} fell)" if e["fell"] else "") for e in entries]
    m, sd = HUMAN["platform_percent"]
    best = _closest(entries, m)
    if best is None:
        return "; ".join(parts) or "no walker measured", "differs", "no walker walked the window"
    pct_ok = abs(best["percent"] - m) <= sd
    bout_ok = _near(best["bout_steps"], HUMAN["platform_bout_steps"])
    verdict = "agrees" if pct_ok and bout_ok else "partly" if pct_ok or bout_ok else "differs"
    falls = [e for e in entries if e["fell"]]
    reason = (f"people: {m} ± {sd}%, bouts {HUMAN['platform_bout_steps']} steps (longer than side by side, "
              f"{HUMAN['side_by_side_bout_steps']}); closest in % at {100 * best['amplitude']:g} cm, whose bouts are "
              f"{fmt(best['bout_steps'], '.1f')} steps")
    if falls:
        reason += "; " + ", ".join(f"{e['fell']} of {e['n']} fell at {100 * e['amplitude']:g} cm" for e in falls) + \
            f" (people walk on {100 * HUMAN['platform_walked_amplitude']:g} cm, Symmetry 2021)"
    return "; ".join(parts), verdict, reason


def _near(v, target, factor=1.5):
    """v within a factor of target (bout lengths: the same order, not the same number)."""
    return v is not None and target / factor <= v <= target * factor


def judge_dynamics(metronome_rows, paired_rows):
    """The gait dynamics study's report row (text, verdict, reason): DFA α, stride-time CV and %
    synchronized solo, paired, forced and paced by a metronome, against the people's ordering (α
    similar solo and paired, lower forced or paced; CV higher then)."""
    met = {d["pulse_amplitude"]: d for d in dynamics(metronome_rows, "pulse_amplitude", "b")}
    pair = {d["pulse_amplitude"]: d for d in dynamics(paired_rows, "pulse_amplitude", "a")}
    solo, weak, forced, metro = met.get(0.0), pair.get(0.5), pair.get(2.0), met.get(1.5)
    named = [("solo", solo), ("paired (pulse 0.5)", weak), ("forced (pulse 2.0)", forced), ("metronome (pulse 1.5)", metro)]
    text = "; ".join(f"{n}: α {pm(d['alpha'], d['alpha_sd'], '.2f')}, CV {fmt(None if d['cv'] is None else 100 * d['cv'], '.2f')}%"
                     f", {fmt(d['percent'], '.0f')}% synchronized" for n, d in named if d is not None)
    if any(d is None or d["alpha"] is None for _, d in named):
        return text or "missing conditions", "differs", "a condition has no DFA (too few strides, or it fell)"
    similar = abs(weak["alpha"] - solo["alpha"]) <= 0.1
    lower = forced["alpha"] < solo["alpha"] - 0.1 and metro["alpha"] < solo["alpha"] - 0.1
    more_variable = forced["cv"] > solo["cv"] and metro["cv"] > solo["cv"]
    ordering = similar and lower
    verdict = "agrees" if ordering and more_variable else "partly" if ordering or similar or lower else "differs"
    reason = ("people (Nessler et al.): α similar solo and paired, lower when synchronization is forced or paced by "
              "a metronome, and stride-time variability higher then")
    if ordering and not more_variable:
        reason += ("; the model has the α ordering but its stride times vary less when forced or paced (CV "
                   f"{100 * solo['cv']:.2f}% solo, {100 * forced['cv']:.2f}% forced, {100 * metro['cv']:.2f}% paced)")
    return text, verdict, reason
