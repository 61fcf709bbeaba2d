"""Short versions of the perturbation and terrain studies (paper §6-2, §6-3)."""

import csv
from pathlib import Path

import numpy as np
import pytest

from entrain.analysis import perturbation
from entrain.scenarios.load import load_scenario
from entrain.scenarios.sweep import run_sweep
from entrain.walkers import Push, Slope, Walker

EXAMPLES = Path(__file__).resolve().parents[1] / "scenarios" / "examples"


def _short(name, **vary_values):
    sw = load_scenario(EXAMPLES / f"{name}.yaml")
    data = sw.model_dump(by_alias=True)
    for v in data["vary"]:
        key = v["label"] or (v["path"] if isinstance(v["path"], str) else v["path"][0])
        if key in vary_values:
            v.update({"values": vary_values[key], "from": None, "to": None, "step": None})
    return type(sw).model_validate(data)


def test_swing_shank_push_survived_at_every_onset_in_swing_and_recovers(tmp_path):
    """200 N forward on the swing shank for 0.2 s (Fig. 6), at the six onsets of the shipped
    study (0 to 0.25 s after the left toe-off): every push falls wholly within the left swing
    (by the unpushed walker's contact events), is survived and recovered; pushed as long into
    the right swing the walker recovers alike (the gait is mirror symmetric)."""
    from entrain.walkers.layout import LIFTOFF, TOUCHDOWN

    sw = load_scenario(EXAMPLES / "push_phases_swing.yaml")
    s = run_sweep(sw, tmp_path, workers=2)
    rows = list(csv.DictReader(open(tmp_path / "rows.csv")))
    assert s.complete and len(rows) == 6
    plain = Walker(locate_events=True)
    plain.run(12.0)
    t, kind = _left_events(plain)
    off = t[(kind == LIFTOFF) & (t >= 10.0)][0]
    down = t[(kind == TOUCHDOWN) & (t > off)][0]
    for r in rows:
        onset = float(r["push_onset"])
        assert onset == pytest.approx(off + float(r["delay"]), abs=1e-9) and onset + 0.2 < down, r
        assert r["status"] == "ok" and r["recovered"] == "True", r
    assert (tmp_path / "recovery.png").exists() and all(len(r["steps_after"].split()) >= 8 for r in rows)
    mirrored = Walker(locate_events=True, pushes=[Push("swing_shank", (200.0, 0.0), 10.0, 0.2, after="right_toe_off",
                                                       delay=0.1)])
    rec = perturbation.recovery(mirrored.run(25.0), mirrored.push_onsets()[0])
    row = next(r for r in rows if float(r["delay"]) == 0.1)
    assert mirrored._swing_sides == {0: "right"}
    assert rec.steps_to_recover == int(row["steps_to_recover"])
    assert rec.recovery_time == pytest.approx(float(row["recovery_time"]), abs=2e-3)


def test_swing_leg_is_the_foot_off_the_floor():
    w = Walker(pushes=[Push("swing_shank", (200.0, 0.0), 10.3, 0.2)])
    w.run(10.31)
    assert w._swing_sides == {0: "left"} and w.state.active.tolist() == [1, 0]


def test_push_between_grid_points_acts_on_the_steps_it_spans():
    """A push starting between two grid points acts over the steps its start and end round
    to (it once started only at its end, and lasted until the next chunk). Same for a swing
    leg target, resolved when the push starts."""
    def run(start, body="trunk"):
        w = Walker(pushes=[Push(body, (288.0, 0.0), start, 0.2)])
        w.run(10.5)
        return w
    on_grid = run(10.0).trajectory.rows
    assert np.array_equal(run(10.0000321).trajectory.rows, on_grid)  # rounds to 10.0
    assert run(10.3001, "swing_shank")._swing_sides == {0: "left"}  # the left foot is up at 10.3
    hip_vx = lambda w: w.trajectory.rows[:, 1 + 6]
    quiet = Walker()
    quiet.run(10.5)
    kick = hip_vx(run(10.0)) - hip_vx(quiet)
    t = on_grid[:, 0]
    assert np.abs(kick[t <= 10.0]).max() == 0 and kick[(t > 10.05) & (t < 10.2)].min() > 0.01


def test_large_push_falls_with_its_time():
    tr = Walker(pushes=[Push("trunk", (700.0, 0.0), 10.0, 0.2)]).run(20.0)
    assert tr.status == "fell" and 10.0 < tr.fall_time < 13.0 and f"{tr.fall_time:.4f}" in tr.reason
    rec = perturbation.recovery(tr, 10.0)
    assert rec.recovered is False and rec.steps_to_recover is None


@pytest.mark.parametrize("grade", [-0.05, 0.05])
def test_five_percent_slopes_walkable(grade):
    tr = Walker(terrain=Slope(grade, start=5.0)).run(30.0)
    assert tr.status == "ok" and tr.q[-1, 0] > 30.0


@pytest.mark.parametrize("grade", [-0.25, 0.15])
def test_steep_slopes_fall_with_time(grade):
    tr = Walker(terrain=Slope(grade, start=5.0)).run(30.0)
    assert tr.status == "fell" and tr.fall_time is not None and "hip" in tr.reason


def test_slope_sweep_short(tmp_path):
    """Corner and smooth entries: 5% either way is walked with both, 15% uphill with neither;
    15% downhill — the paper's limit — falls through the corner and is walked through a 3 m
    entry (the corner, not the grade, is what the walker cannot take)."""
    sw = _short("slope_sweep_enter", **{"terrain.grade": [-0.15, -0.05, 0.0, 0.05, 0.15], "terrain.entry": [0.0, 3.0]})
    s = run_sweep(sw, tmp_path, workers=2)
    rows = {(r["terrain.grade"], r["terrain.entry"]): r for r in csv.DictReader(open(tmp_path / "rows.csv"))}
    status = lambda e: [rows[(g, e)]["status"] for g in ("-0.15", "-0.05", "0.0", "0.05", "0.15")]
    assert status("0.0") == ["fell", "ok", "ok", "ok", "fell"]
    assert status("3.0") == ["ok", "ok", "ok", "ok", "fell"]
    # walking downhill is faster with longer strides, uphill slower and shorter
    L = lambda g: float(rows[(g, "0.0")]["stride_length"])
    assert L("-0.05") > L("0.0") > L("0.05")
    assert s.status_counts == {"ok": 7, "fell (walker)": 3}


def test_sinusoid_continued_to_a_new_wavelength_keeps_the_floor_under_the_walker():
    from entrain.walkers import Sinusoid

    floor = Sinusoid(0.01, 4.0, start=3.0)
    x = 57.3
    new = floor.continued("wavelength", 4.4, x)
    assert new.wavelength == 4.4 and new.height(x) == pytest.approx(floor.height(x), abs=1e-12)
    assert new.slope(x) * 4.4 == pytest.approx(floor.slope(x) * 4.0, rel=1e-6)  # same phase
    assert floor.continued("amplitude", 0.02, x).amplitude == 0.02
    with pytest.raises(ValueError, match="no parameter 'colour'"):
        floor.continued("colour", 1.0, x)


def _left_events(w):
    from entrain.walkers.layout import EV_FOOT, EV_KIND, EV_T

    ev = w.trajectory.event_rows
    ev = ev[ev[:, EV_FOOT] == 1]
    return ev[:, EV_T], ev[:, EV_KIND]


def test_push_started_by_toe_off_lands_in_the_swing():
    """``after: left_toe_off, delay: 0.05``: the push begins 0.05 s after the first left toe-off
    from 10 s, and all of its 0.2 s falls between that toe-off and the next left touchdown (the
    left foot off the floor: the push is on the swing leg). The clock push at 10 s of the old
    study started with the left foot still down; in real swing the kick throws the thigh
    further forward (Fig. 6a: nearly horizontal)."""
    from entrain.walkers.layout import LIFTOFF, THIGH_L, TOUCHDOWN

    gait = Walker(locate_events=True, pushes=[Push("left_shank", (200.0, 0.0), 10.0, 0.2, after="left_toe_off",
                                                   delay=0.05)])
    gait.run(12.0)
    onset = gait.push_onsets()[0]
    t, kind = _left_events(gait)
    off = t[(kind == LIFTOFF) & (t >= 10.0)][0]
    assert onset == pytest.approx(off + 0.05, abs=1e-12)
    down_after = t[(kind == TOUCHDOWN) & (t > off)][0]
    assert off < onset and onset + 0.2 < down_after  # the whole push in the left swing
    clock = Walker(locate_events=True, pushes=[Push("left_shank", (200.0, 0.0), 10.0, 0.2)])
    clock.run(12.0)
    t_c, kind_c = _left_events(clock)
    assert kind_c[t_c <= 10.0][-1] == TOUCHDOWN  # at 10 s the left foot was on the floor: a push in stance
    # the left thigh's largest forward angle from vertical (angles from +x, clockwise: pi/2 is down)
    thigh = lambda w: np.degrees(np.pi / 2 - w.trajectory.state[:, THIGH_L]).max()
    assert thigh(gait) > 75.0 > thigh(clock)  # Fig. 6a: nearly horizontal, only when pushed in swing


def test_push_started_by_an_event_is_exact():
    """Waiting for the event changes nothing: a zero-force gait push leaves the run bit-identical,
    the same push run in 0.25 s pieces gives the same numbers, and so does the push given on the
    clock at the onset found; with delay 0 it starts at the event itself."""
    def walker(**push):
        w = Walker(locate_events=True, pushes=[Push("left_shank", **push)] if push else [])
        return w

    plain = walker()
    plain.run(12.0)
    ghost = walker(force=(0.0, 0.0), start=10.0, duration=0.2, after="left_toe_off", delay=0.05)
    ghost.run(12.0)
    assert np.array_equal(ghost.trajectory.rows, plain.trajectory.rows)
    whole = walker(force=(200.0, 0.0), start=10.0, duration=0.2, after="left_toe_off", delay=0.05)
    whole.run(12.0)
    pieces = walker(force=(200.0, 0.0), start=10.0, duration=0.2, after="left_toe_off", delay=0.05)
    for _ in range(48):
        pieces.run(0.25)
    assert np.array_equal(pieces.trajectory.rows, whole.trajectory.rows)
    on_clock = walker(force=(200.0, 0.0), start=whole.push_onsets()[0], duration=0.2)
    on_clock.run(12.0)
    assert np.array_equal(on_clock.trajectory.rows, whole.trajectory.rows)
    at_event = walker(force=(200.0, 0.0), start=10.0, duration=0.2, after="left_toe_off")
    at_event.run(11.0)
    assert at_event.push_onsets()[0] == pytest.approx(whole.push_onsets()[0] - 0.05, abs=1e-12)


def test_push_delay_needs_its_event():
    from entrain.scenarios.load import ScenarioError, parse_scenario
    from entrain.walkers import ParameterError

    with pytest.raises(ParameterError, match="push delay is counted from a gait event"):
        Push("left_shank", (200.0, 0.0), 10.0, 0.2, delay=0.05)
    text = ("name: p\nduration: 5.0\nwalkers: [{name: a}]\nperturbations:\n"
            "  - {walker: a, body: left_shank, force: [200.0, 0.0], start: 1.0, duration: 0.2, after: left_toeoff}\n")
    with pytest.raises(ScenarioError, match=r"p.yaml:5: perturbations\[0\].after: .*'left_toe_off'"):
        parse_scenario(text, "p.yaml")


def test_continuation_marks_the_holds_that_fell_and_where_it_started_again(tmp_path, monkeypatch):
    """u0 5.5 → 1.0 → 5.6: at u0 = 1.0 the drive is too weak to walk and the hold falls; the
    row says so, the next hold says it started again from the state of 5.5, the summary lists
    the fall by pass, and both figures draw it as a labelled cross."""
    import yaml

    from entrain.analysis import bifurcation
    from entrain.scenarios.load import parse_scenario

    base = {"name": "b", "duration": 5.0, "walkers": [{"name": "a"}]}
    sw = parse_scenario(yaml.safe_dump({"name": "s", "kind": "sweep", "mode": "continuation", "base": base,
                                        "vary": [{"path": "walkers.0.u0", "values": [5.5, 1.0, 5.6]}],
                                        "continuation": {"hold": 6.0, "settle": 4.0}}))
    labels = []
    real = bifurcation.save_figure

    def spy(fig, path):
        labels.append([t for ax in fig.axes for t in ax.get_legend_handles_labels()[1]])
        return real(fig, path)

    monkeypatch.setattr(bifurcation, "save_figure", spy)
    s = run_sweep(sw, tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "rows.csv")))
    assert [r["status"] for r in rows] == ["ok", "fell", "ok"]
    assert [r["restarted_from"] for r in rows] == ["", "", "5.5"]
    tr = s.transitions
    assert tr.fell_up == [1.0] and tr.fell_down == [] and tr.restarted == [[5.6, 5.5, "up"]]
    assert len(labels) == 2 and all("fell, going up" in ls for ls in labels)


def test_steady_state_of_a_deck_response_starts_when_its_build_up_is_over():
    """A deck ringing up as 1 − exp(−t/18 s) (ζ 0.5% at 1.78 Hz) has 10 s windows whose RMS is
    (1 − e^(−t/18))/√2 at their middles: from 30 s every window is within 15% of the later ones'
    mean, from 20 s not (0.79 against 0.94); a steady sine is steady from its start and a
    response that keeps growing never is."""
    from entrain.analysis.floor import steady_from

    t = np.arange(0.0, 90.0, 0.01)
    carrier = np.sin(2 * np.pi * 1.78 * t)
    assert steady_from(t, (1 - np.exp(-t / 18.0)) * carrier) == pytest.approx(30.0)
    assert steady_from(t, carrier) == pytest.approx(0.0)
    assert steady_from(t, np.exp(t / 20.0) * carrier) is None


def test_push_started_by_an_event_in_lockstep_walkers():
    """Walkers advanced together share their kernel calls: the gait push of one finds its onset
    exactly as alone, and the other walker's numbers are untouched by the extra cuts."""
    from entrain.walkers import run_lockstep

    def pushed():
        return Walker(locate_events=True, pushes=[Push("left_shank", (200.0, 0.0), 10.0, 0.2, after="left_toe_off",
                                                       delay=0.05)])
    alone, other_alone = pushed(), Walker(locate_events=True)
    alone.run(11.0)
    other_alone.run(11.0)
    a, b = pushed(), Walker(locate_events=True)
    run_lockstep([a, b], 11.0)
    assert a.push_onsets() == alone.push_onsets()
    assert np.array_equal(a.trajectory.rows, alone.trajectory.rows)
    assert np.array_equal(b.trajectory.rows, other_alone.trajectory.rows)
