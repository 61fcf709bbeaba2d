"""Sweeps: grids, continuation with hysteresis, resumption, Dask = local, bad definitions."""

import csv
import subprocess
import sys

import pytest
import yaml

from entrain.scenarios.load import ScenarioError, parse_scenario
from entrain.scenarios.sweep import run_sweep

BASE = {"name": "b", "duration": 6.0, "walkers": [{"name": "a"}]}


def _sweep(**kw):
    return {"name": "s", "kind": "sweep", "base": BASE, "vary": [{"path": "walkers.0.u0", "values": [5.0, 5.5]}], **kw}


def _rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_small_continuation_finds_hysteresis(tmp_path):
    """u0 up from the walk finds walk -> run; back down, run -> walk at a lower u0; on each branch
    stride length rises and stride period falls with u0."""
    sw = parse_scenario(yaml.safe_dump({
        "name": "h", "kind": "sweep", "mode": "continuation",
        "base": {"name": "b", "duration": 1.0, "walkers": [{"name": "a", "u0": 5.5}]},
        "vary": [{"path": "walkers.0.u0", "from": 6.6, "to": 8.1, "step": 0.3}],
        "continuation": {"hold": 8.0, "settle": 6.0, "down_to": 6.0}}))
    s = run_sweep(sw, tmp_path)
    assert s.complete
    w2r, r2w = s.transitions.walk_to_run, s.transitions.run_to_walk
    assert w2r is not None and r2w is not None and r2w < w2r
    assert 7.5 <= w2r <= 8.1 and 6.0 <= r2w <= 7.2
    rows = [r for r in s.transitions.per_value if not r["fell"]]
    for direction in ("up", "down"):
        for gait in ("walk", "run"):
            branch = sorted((r["u0"], r["stride_length"], r["stride_period"]) for r in rows
                            if r["direction"] == direction and r["gait"] == gait)
            for (u_a, L_a, T_a), (u_b, L_b, T_b) in zip(branch, branch[1:]):
                assert L_b > L_a and T_b < T_a, (direction, gait, branch)
    assert (tmp_path / "bifurcation.png").exists() and (tmp_path / "bifurcation_diagram.png").exists()
    rows = list(csv.DictReader(open(tmp_path / "rows.csv")))
    ok = [r for r in rows if r["status"] == "ok"]
    assert ok and all(len(r["stride_lengths"].split()) >= 2 for r in ok)  # every stride kept


def test_grid_from_to_step_and_product(tmp_path):
    sw = parse_scenario(yaml.safe_dump(_sweep(vary=[{"path": "walkers.0.u0", "from": 5.25, "to": 5.75, "step": 0.25},
                                                    {"path": "walkers.0.start.spread", "values": [0.2, 0.3]}])))
    s = run_sweep(sw, tmp_path, workers=2)
    rows = _rows(tmp_path / "rows.csv")
    assert s.n_rows == 6 and [r["index"] for r in rows] == [str(i) for i in range(6)]
    assert [r["walkers.0.u0"] for r in rows] == ["5.25", "5.25", "5.5", "5.5", "5.75", "5.75"]
    assert [r["walkers.0.start.spread"] for r in rows] == ["0.2", "0.3"] * 3
    assert all(r["status"] == "ok" for r in rows)


def test_interrupted_sweep_resumes_without_redoing_rows(tmp_path):
    doc = yaml.safe_dump(_sweep(vary=[{"path": "walkers.0.u0", "values": [4.8, 5.1, 5.4, 5.7, 6.0]}]))
    full = run_sweep(parse_scenario(doc), tmp_path / "full", workers=2)
    part = run_sweep(parse_scenario(doc), tmp_path / "part", workers=2, limit=2)
    assert part.n_rows == 2 and not part.complete
    with open(tmp_path / "part" / "rows.csv", "a") as f:
        f.write("4,5.7,ok,")  # a torn line, as a crash mid-write leaves it
    done_before = {r["index"]: r for r in _rows(tmp_path / "part" / "rows.csv") if r["index"] != "4"}
    calls = []
    import entrain.scenarios.sweep as sweep_mod
    real = sweep_mod.run_points

    def spy(tasks, **kw):
        tasks = list(tasks)
        calls.extend(i for i, _, _ in tasks)
        return real(tasks, **kw)

    sweep_mod.run_points = spy
    try:
        resumed = run_sweep(parse_scenario(doc), tmp_path / "part", workers=2)
    finally:
        sweep_mod.run_points = real
    assert resumed.complete
    assert sorted(calls) == sorted(set(range(5)) - {int(i) for i in done_before})
    assert _rows(tmp_path / "part" / "rows.csv") == _rows(tmp_path / "full" / "rows.csv")
    del full


def test_dask_local_cluster_gives_the_same_rows(tmp_path):
    pytest.importorskip("distributed")
    doc = yaml.safe_dump(_sweep(vary=[{"path": "walkers.0.u0", "values": [5.2, 5.8]}]))
    run_sweep(parse_scenario(doc), tmp_path / "local", workers=2)
    run_sweep(parse_scenario(doc), tmp_path / "dask", workers=2, dask=True)
    assert _rows(tmp_path / "local" / "rows.csv") == _rows(tmp_path / "dask" / "rows.csv")


@pytest.mark.parametrize("vary,words", [
    ([{"path": "walkers.0.u9", "values": [1.0]}], "unknown parameter path 'walkers.0.u9'"),
    ([{"path": "walkers.3.u0", "values": [1.0]}], "unknown parameter path 'walkers.3.u0'"),
    ([{"path": "terrain.colour", "values": [1.0]}], "unknown parameter path 'terrain.colour'"),
    ([{"path": "walkers.0.u0", "values": []}], "the grid is empty"),
    ([{"path": "walkers.0.u0", "from": 5.0, "to": 6.0, "step": -0.1}], "wrong sign"),
    ([{"path": "walkers.0.u0", "from": 5.0, "to": 6.0}], "from, to and step"),
    ([{"path": "walkers.0.params.l1", "values": [-0.5]}], "walkers[0].params.l1: must be > 0"),
    ([{"path": "walkers.0.params.l1", "values": [0.5, float("nan")]}], "finite number"),
])
def test_bad_sweeps_rejected(vary, words, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_sweep(vary=vary)))
    proc = subprocess.run([sys.executable, "-m", "entrain", "validate", str(path)], capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert any(l.startswith(f"{path}:") and "vary" in l and words in l for l in proc.stderr.splitlines()), proc.stderr


def test_continuation_needs_a_walker_parameter():
    with pytest.raises(ScenarioError, match="continuation varies a walker parameter"):
        parse_scenario(yaml.safe_dump(_sweep(mode="continuation", vary=[{"path": "terrain.type", "values": [1.0]}])))


def test_rows_table_shows_axes_and_results(tmp_path):
    from entrain.scenarios.results import read_rows, rows_table

    path = tmp_path / "rows.csv"
    lines = ["index,terrain.grade,status,fall_time,speed,extra"]
    lines += [f"{i},{0.01 * i:.2f},{'ok' if i < 70 else 'fell'},{'' if i < 70 else 12.5},1.3,x" for i in range(80)]
    path.write_text("\n".join(lines) + "\n")
    table = rows_table(read_rows(path), ["terrain.grade"]).splitlines()
    assert table[0].split() == ["terrain.grade", "status", "fall_time", "speed"]  # extra is left to the CSV
    assert table[1].split() == ["0", "ok", "-", "1.3"] and table[-2].split() == ["0.79", "fell", "12.5", "1.3"]
    assert "80 rows" in table[-1] and "..." in "".join(table)


def test_continuation_goes_on_after_a_fall_from_a_state_that_stood(tmp_path):
    """A value at which the walker falls is reported as a fall; the next value starts again from
    the last state that stood, so one fall does not end the diagram."""
    sw = parse_scenario(yaml.safe_dump(_sweep(mode="continuation", vary=[{"path": "walkers.0.u0", "values": [5.5, 1.0, 5.6]}],
                                              continuation={"hold": 6.0, "settle": 4.0})))
    run_sweep(sw, tmp_path)
    rows = _rows(tmp_path / "rows.csv")
    assert [r["status"] for r in rows] == ["ok", "fell", "ok"] and rows[1]["fall_time"]
    assert rows[2]["gait"] == "walk" and float(rows[2]["speed"]) > 1.0


def test_sweep_rows_carry_the_gait_class_and_draw_it(tmp_path):
    """With analysis.dynamics, each row has gait_class, period, lyapunov_per_s and the leading
    multiplier's modulus; a one-axis sweep draws dynamics.png."""
    from entrain.scenarios.spec import Scenario
    from entrain.scenarios.results import result_columns, result_row
    from entrain.scenarios.summary import RunSummary
    from entrain.analysis.figures import dynamics_profile

    scn = Scenario.model_validate({**BASE, "analysis": {"dynamics": True}})
    assert result_columns(scn)[-5:] == ["gait_class", "period", "lyapunov_per_s", "leading_multiplier", "error"]
    walker = {"status": "ok", "fall_time": None, "speed": 1.3, "stride_length": 1.4, "stride_period": 1.1,
              "duty_factor": 0.56, "double_support": 0.12, "flight": 0.0, "n_strides": 9, "gait": "walk",
              "dynamics": {"status": "ok", "gait_class": "period-3", "period": 3, "lyapunov_per_s": -0.06, "leading_multiplier": 1.0,
                           "floquet_multipliers": [[0.6, 0.8], [0.1, 0.0]]}}
    row = result_row(scn, RunSummary.from_json({"walkers": {"a": walker}}))
    assert row["gait_class"] == "period-3" and row["period"] == 3 and row["leading_multiplier"] == 1.0
    records = [{"x": 4.3, "status": "ok", "gait_class": "period-3", "lyapunov_per_s": -0.06, "stride_length": 1.44},
               {"x": 4.25, "status": "ok", "gait_class": "chaotic", "lyapunov_per_s": 0.1, "stride_length": None},
               {"x": 4.2, "status": "fell", "gait_class": None, "lyapunov_per_s": None, "stride_length": None}]
    dynamics_profile(records, "x", tmp_path / "dynamics.png", "t")
    assert (tmp_path / "dynamics.png").stat().st_size > 1000


NOISY_WALKER = {"name": "a", "params": {"neural_sd": 0.05, "drive_sd": 0.05, "motor_sd": 0.5, "noise_start": 0.5,
                                        "noise_seed": 3}}


def test_a_noisy_continuation_resumed_gives_the_uninterrupted_rows(tmp_path):
    """The resumed run goes on from the noise states of the snapshot (they were dropped: the noise
    started again from its seed's stationary draw, and the rows after the resumption differed)."""
    def sweep():
        return parse_scenario(yaml.safe_dump({**_sweep(mode="continuation",
                                                       vary=[{"path": "walkers.0.u0", "values": [5.5, 5.7]}],
                                                       continuation={"hold": 6.0, "settle": 2.0, "down_to": 5.5}),
                                              "base": {**BASE, "walkers": [NOISY_WALKER]}}))
    run_sweep(sweep(), tmp_path / "whole")
    run_sweep(sweep(), tmp_path / "resumed", limit=1)
    run_sweep(sweep(), tmp_path / "resumed")
    whole = _rows(tmp_path / "whole" / "rows.csv")
    assert len(whole) == 3 and all(r["status"] == "ok" and int(r["n_strides"]) >= 1 for r in whole)
    assert _rows(tmp_path / "resumed" / "rows.csv") == whole
