"""The summary blocks (analysis.summaries): every block's figures have a kind, a doc and round-trip
through JSON; a summary.json read back is checked field by field and a wrong value is named by its
key path; the sweep rows' columns and their CSV types come from the blocks."""

import dataclasses
import json
import math
import typing

import pytest

from entrain.analysis.bifurcation import Transitions
from entrain.analysis.chaos import Dynamics
from entrain.analysis.floor import FloorLock, FloorSteps, FloorSummary, FloorWalker
from entrain.analysis.gait import Gait
from entrain.analysis.perturbation import Recovery
from entrain.analysis.stride import StrideDynamics
from entrain.analysis.summaries import BLOCK, MAPPING, Block, _strip_none, kind_of, to_json
from entrain.analysis.sync import PairSync, StepSync
from entrain.scenarios import results
from entrain.scenarios.summary import RunSummary, SweepSummary, WalkerSummary

BLOCKS = [Gait, Recovery, StrideDynamics, PairSync, StepSync, Dynamics, FloorLock, FloorSteps, FloorWalker,
          FloorSummary, WalkerSummary, RunSummary, Transitions, SweepSummary]


@pytest.mark.parametrize("block", BLOCKS, ids=lambda b: b.__name__)
def test_every_figure_has_a_kind_a_doc_and_a_default(block):
    assert issubclass(block, Block) and dataclasses.is_dataclass(block)
    made = block()  # every figure has a default: a block can be made before it is measured
    for f in dataclasses.fields(block):
        optional = _strip_none(typing.get_type_hints(block)[f.name]) is not typing.get_type_hints(block)[f.name]
        assert optional or getattr(made, f.name) is not None, f"{block.__name__}.{f.name}: a None default, not optional"
        assert block.field_kind(f.name) and block.field_doc(f.name), f"{block.__name__}.{f.name} has no kind or doc"


@pytest.mark.parametrize("block", BLOCKS, ids=lambda b: b.__name__)
def test_a_block_round_trips_through_json(block):
    b = block()
    data = json.loads(json.dumps(b.to_json()))
    assert block.from_json(data) == b


def test_a_run_summary_round_trips_with_its_nested_blocks():
    s = RunSummary(scenario="t", duration=5.0, dt=5e-4, seed=1,
                   walkers={"a": WalkerSummary(status="ok", speed=1.38, n_strides=4, gait="walk",
                                               recovery=Recovery(push_onset=10.0, recovered=True, steps_after=[1.1, 0.9]),
                                               stride_dynamics=StrideDynamics(n_strides=4, stride_time_cv=0.01))},
                   sync={"a~b": PairSync(locked=True, plv=0.99, steps=StepSync(n_steps=8, n_bouts=1))},
                   floor=FloorSummary(kind="platform", response={"rms_acceleration": 0.3},
                                      walkers={"a": FloorWalker(steps=FloorLock(locked=True, plv=0.95)), "b": None}))
    back = RunSummary.from_json(json.loads(json.dumps(s.to_json())))
    assert back == s and back.pair("a", "b").steps.n_bouts == 1 and back.floor.walkers["a"].steps.locked


def test_a_sweep_summary_round_trips_with_its_transitions_and_cohort(tmp_path):
    s = SweepSummary(sweep="h", mode="continuation", n_rows=3, n_grid=3, complete=True, vary=["u0"], hold=8.0,
                     transitions=Transitions(parameter="u0", walk_to_run=8.0, run_to_walk=6.8, coexistence=[6.8, 7.9],
                                             fell_up=[1.0], restarted=[[5.6, 5.5, "up"]],
                                             per_value=[{"u0": 5.5, "gait": "walk", "fell": False}]),
                     cohort={"n_members": 2, "mean": {"a.speed": 1.3}}, figure="bifurcation.png")
    (tmp_path / "summary.json").write_text(json.dumps(s.to_json()))
    back = SweepSummary.read(tmp_path / "summary.json")
    assert back == s and back.transitions.restarted[0][2] == "up"


def test_nan_and_inf_are_written_as_null():
    assert to_json(PairSync(plv=math.nan, dx_final=math.inf)) | {} == {**PairSync().to_json(), "plv": None, "dx_final": None}


@pytest.mark.parametrize("cls, data, where", [
    (RunSummary, {"walkers": {"a": {"speed": "fast"}}}, "walkers.a.speed"),
    (RunSummary, {"walkers": {"a": {"speed": float("nan")}}}, "walkers.a.speed"),  # json writes NaN; summary.json never does
    (RunSummary, {"walkers": {"a": {"speed": 1e400}}}, "walkers.a.speed"),  # inf
    (RunSummary, {"duration": 10 ** 400}, "duration"),  # too large for a float
    (RunSummary, {"walkers": {"a": {"n_strides": 2.5}}}, "walkers.a.n_strides"),
    (RunSummary, {"walkers": {"a": {"n_strides": -5}}}, "walkers.a.n_strides"),
    (RunSummary, {"walkers": {"a": {"speed": 1.3}}}, "walkers.a"),  # no status: a verdict is never a default
    (RunSummary, {"walkers": {"a b": {"stauts": "ok"}}}, "walkers['a b']"),
    (RunSummary, {"walkers": {"a": {"status": "ok"}}, "sync": {"a~b": {"plv": 0.9}}}, "sync.a~b"),  # no locked
    (RunSummary, {"walkers": {"a": {"recovery": {"recovered": "yes"}}}}, "walkers.a.recovery.recovered"),
    (RunSummary, {"sync": {"a~b": {"steps": {"n_bouts": True}}}}, "sync.a~b.steps.n_bouts"),
    (RunSummary, {"walkers": []}, "walkers"),
    (RunSummary, {"walkers": None}, "walkers"),
    (RunSummary, {"sync": {"a~b": {"locked": None}}}, "sync.a~b.locked"),
    (RunSummary, {"floor": {"walkers": {"a": {"steps": 3}}}}, "floor.walkers.a.steps"),
    (RunSummary, {"walkers": {"a": {"dynamics": {"floquet_multipliers": [[0.5, "x"]]}}}}, "walkers.a.dynamics.floquet_multipliers[0][1]"),
    (SweepSummary, {"sweep": "s", "mode": "independent", "n_rows": 2, "n_grid": 2, "complete": "yes"}, "complete"),
    (SweepSummary, {"sweep": "s", "mode": "independent", "n_rows": 2, "n_grid": 2}, "SweepSummary"),  # no complete: no default
    (SweepSummary, {"sweep": "s", "mode": "continuation", "n_rows": 1, "n_grid": 1, "complete": True,
        "transitions": {"parameter": "u0", "walk_to_run": "8"}}, "transitions.walk_to_run"),
    (SweepSummary, {"sweep": "s", "mode": "independent", "n_rows": -1, "n_grid": 2, "complete": False}, "n_rows"),
])
def test_a_wrong_value_in_summary_json_is_named_by_its_key_path(tmp_path, cls, data, where):
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError) as e:
        cls.read(path)
    assert str(e.value).startswith(f"{path}: {where}:"), str(e.value)


def test_summary_json_that_is_not_json_is_named(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text("{'walkers': ")
    with pytest.raises(ValueError, match="summary.json: not JSON"):
        RunSummary.read(path)
    path.write_bytes(b'{"walkers": {"\xff": {}}}')
    with pytest.raises(ValueError, match="summary.json: not UTF-8"):
        RunSummary.read(path)
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ValueError, match="summary.json: nested too deeply"):
        RunSummary.read(path)


def test_a_summary_json_that_is_not_a_regular_file_is_refused_without_waiting(tmp_path):
    import os

    (tmp_path / "dir" / "summary.json").mkdir(parents=True)
    fifo = tmp_path / "fifo" / "summary.json"
    fifo.parent.mkdir()
    os.mkfifo(fifo)  # opening it for reading would wait for a writer forever
    for path in (tmp_path / "dir" / "summary.json", fifo, tmp_path / "missing.json"):
        with pytest.raises(ValueError, match="not a regular file"):
            RunSummary.read(path)


def test_nan_in_a_list_round_trips_as_null():
    rec = Recovery(steps_after=[1.0, math.nan])
    assert Recovery.from_json(json.loads(json.dumps(rec.to_json()))).steps_after == [1.0, None]


def test_unknown_keys_are_left_out_and_build_nothing(tmp_path):
    """summary.json is data: a key naming a class or code is ignored, never looked up."""
    s = RunSummary.from_json({"walkers": {"a": {"status": "ok", "__class__": "os.system", "extra": 1}},
                              "__reduce__": ["os.system", ["true"]]})
    assert s.walkers["a"] == WalkerSummary(status="ok")


def test_the_row_columns_and_their_csv_kinds_come_from_the_blocks():
    assert results.GAIT_KEYS == Gait.row_fields() and "fell" not in results.GAIT_KEYS
    assert results.SYNC_KEYS == ("locked", "in_step", "plv", "relative_phase_deg", "period_ratio", "dx_max_late")
    for block in (Gait, Recovery, Dynamics, StrideDynamics, PairSync, StepSync, FloorLock):
        for name in block.row_fields():
            assert results._kind(f"a.{name}") == block.field_kind(name) not in (BLOCK, MAPPING), (block, name)


def test_a_figure_name_has_one_kind_in_every_block():
    """A column is typed by its name: two blocks may share a figure only with the same kind."""
    seen = {}
    for block in BLOCKS:
        for f in dataclasses.fields(block):
            seen.setdefault(f.name, set()).add(block.field_kind(f.name))
    assert {n: k for n, k in seen.items() if len(k) > 1} == {}


def test_a_field_type_without_a_kind_is_refused():
    with pytest.raises(TypeError, match="has no kind"):
        kind_of(complex)


def test_a_summary_lacking_what_its_scenario_implies_says_what():
    import yaml

    from entrain.scenarios.load import parse_scenario

    scn = parse_scenario(yaml.safe_dump({
        "name": "t", "duration": 5.0, "walkers": [{"name": "a"}, {"name": "b"}],
        "perturbations": [{"walker": "b", "body": "trunk", "force": [100.0, 0.0], "start": 2.0, "duration": 0.1}]}))
    ok = {"a": {"status": "ok"}, "b": {"status": "ok", "recovery": {"recovered": True}}}
    pair = {"a~b": {"locked": True, "in_step": True}}
    assert RunSummary.from_json({"walkers": ok, "sync": pair}).lacks(scn) is None
    assert RunSummary.from_json({"walkers": {"a": ok["a"]}, "sync": pair}).lacks(scn) == "walker 'b'"
    assert "recovery" in RunSummary.from_json({"walkers": {**ok, "b": {"status": "ok"}}, "sync": pair}).lacks(scn)
    assert RunSummary.from_json({"walkers": ok}).lacks(scn) == "the synchrony of a~b"
