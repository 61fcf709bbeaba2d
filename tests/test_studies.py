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


def test_swing_shank_push_survived_at_every_onset_and_recovers(tmp_path):
    """200 N forward on the swing shank for 0.2 s (Fig. 6), at the eight onsets of the shipped
    study: survived and recovered within 6 steps at every one, and onsets half a stride apart
    (the other leg swinging) recover alike (the gait is mirror symmetric)."""
    sw = load_scenario(EXAMPLES / "push_phases_swing.yaml")
    s = run_sweep(sw, tmp_path, workers=2)
    rows = list(csv.DictReader(open(tmp_path / "rows.csv")))
    assert s["complete"] and len(rows) == 8
    for r in rows:
        assert r["status"] == "ok" and r["recovered"] == "True", r
        assert 0 < int(r["steps_to_recover"]) <= 6
    times = [float(r["recovery_time"]) for r in rows]
    assert times[:4] == pytest.approx(times[4:], abs=1e-3)
    assert (tmp_path / "recovery.png").exists() and all(len(r["steps_after"].split()) >= 8 for r in rows)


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
    assert rec["recovered"] is False and rec["steps_to_recover"] is None


@pytest.mark.parametrize("grade", [-0.05, 0.05])
def test_five_percent_slopes_walkable(grade):
    tr = Walker(terrain=Slope(grade, start=5.0)).run(30.0)
    assert tr.status == "ok" and tr.q[-1, 0] > 30.0


@pytest.mark.parametrize("grade", [-0.25, 0.15])
def test_steep_slopes_fall_with_time(grade):
    tr = Walker(terrain=Slope(grade, start=5.0)).run(30.0)
    assert tr.status == "fell" and tr.fall_time is not None and "hip" in tr.reason


def test_slope_sweep_short(tmp_path):
    s = run_sweep(_short("slope_sweep_enter", **{"terrain.grade": [-0.05, 0.0, 0.05, 0.15]}), tmp_path, workers=2)
    rows = {r["terrain.grade"]: r for r in csv.DictReader(open(tmp_path / "rows.csv"))}
    assert [rows[g]["status"] for g in ("-0.05", "0.0", "0.05", "0.15")] == ["ok", "ok", "ok", "fell"]
    # walking downhill is faster with longer strides, uphill slower and shorter
    assert float(rows["-0.05"]["stride_length"]) > float(rows["0.0"]["stride_length"]) > float(rows["0.05"]["stride_length"])
    assert s["status_counts"] == {"ok": 3, "fell (walker)": 1}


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
