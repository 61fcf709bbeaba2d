"""Moving floors, part 3: the scenario ``floor`` block (validated with the file's line), the
run's summary keys (each walker's synchrony with the floor, the bridge's response); the
floor's Rerun entities are tested in tests/test_rerun.py."""

import numpy as np
import pytest
import yaml

from entrain.analysis import floor as af
from entrain.scenarios.run import run_scenario
from entrain.scenarios.load import ScenarioError, parse_scenario
from entrain.scenarios.spec import build_floor
from entrain.walkers.floor import Bridge, Platform, SineMotion, TableMotion

PLATFORM = {
    "name": "platform", "duration": 12.0,
    "floor": {"type": "platform", "motion": {"type": "sine", "amplitude": 0.01, "frequency": 1.784,
                                             "onset": 2.0, "fade": 2.0}},
    "walkers": [{"name": "a"}],
    "analysis": {"start": 6.0},
    "output": {"log_rate": 50, "figures": False},
}


@pytest.mark.parametrize("change, where", [
    ({"floor": {"type": "platform", "motion": {"type": "sine", "amplitude": -0.01, "frequency": 1.8}}},
     "floor.motion.amplitude: must be >= 0"),
    ({"floor": {"type": "platform", "motion": {"type": "sine", "amplitude": 0.01, "frequency": 1.8}, "length": 3}},
     "platform length needs a start"),
    ({"floor": {"type": "platform", "motion": {"type": "wobble"}}}, "floor.motion"),
    ({"floor": {"type": "platform", "motion": {"type": "table", "times": [0, 1, 1], "heights": [0, 0, 0]}}},
     "motion times must be strictly increasing"),
    ({"floor": {"type": "bridge", "start": 0, "length": 10, "mass": 1e4, "frequency": 1.8, "modes": 9}},
     "floor.modes: must be <= 4"),
    ({"floor": {"type": "bridge", "start": 0, "length": 10, "mass": 1e4, "frequency": 1.8, "stiffness": 3}},
     "floor.stiffness: unknown key"),
    ({"integration": {"locate_events": True}}, "integration.locate_events: must be false with a moving floor"),
    ({"analysis": {"dynamics": True}}, "analysis.dynamics: continues each walker alone"),
])
def test_bad_floor_blocks_are_named_with_their_line(change, where):
    text = yaml.safe_dump({**PLATFORM, **change}, sort_keys=False)
    with pytest.raises(ScenarioError) as e:
        parse_scenario(text, "f.yaml")
    msg = str(e.value)
    assert where in msg and msg.startswith("f.yaml:")


def test_floor_block_builds_the_domain_objects_with_their_defaults():
    scn = parse_scenario(yaml.safe_dump(PLATFORM))
    fl = build_floor(scn.floor)
    assert fl == Platform(SineMotion(0.01, 1.784, onset=2.0, fade=2.0))
    table = {"type": "platform", "start": 2.0, "length": 5.0, "ramp": 0.5,
             "motion": {"type": "table", "times": [0, 1, 2], "heights": [0, 0.01, 0], "periodic": True}}
    t = build_floor(parse_scenario(yaml.safe_dump({**PLATFORM, "floor": table})).floor)
    assert t == Platform(TableMotion((0.0, 1.0, 2.0), (0.0, 0.01, 0.0), periodic=True), 2.0, 5.0, 0.5)
    b = build_floor(parse_scenario(yaml.safe_dump({**PLATFORM, "floor": {"type": "bridge", "start": 1, "length": 30,
                                                                         "mass": 2e4, "frequency": 1.8}})).floor)
    assert b == Bridge(1.0, 30.0, 2e4, 1.8)


def test_platform_scenario_writes_floor_synchrony_and_response(tmp_path):
    scn = parse_scenario(yaml.safe_dump(PLATFORM))
    summary = run_scenario(scn, tmp_path, log=lambda m: None)
    block = summary.floor
    assert block.kind == "platform" and block.phase_from == "prescribed sine"
    steps = block.walkers["a"].steps
    assert isinstance(steps, af.FloorLock) and steps.events == "steps" and steps.ratio == "1:1"
    assert steps.plv > 0.95 and steps.locked  # 1 cm at the free step frequency locks
    r = block.response
    assert r["peak_displacement"] == pytest.approx(0.01, rel=1e-2)
    assert r["peak_acceleration"] == pytest.approx(0.01 * (2 * np.pi * 1.784) ** 2, rel=1e-2)
    # the floor is in the walkers' recording (tests/test_rerun.py reads it), no second file
    assert summary.files["rerun"] == "platform.rrd" and not (tmp_path / "platform_floor.rrd").exists()


def test_bridge_scenario_reports_the_deck_and_the_crowd(tmp_path):
    text = yaml.safe_dump({**PLATFORM, "name": "bridge", "duration": 8.0,
                           "floor": {"type": "bridge", "start": -2.0, "length": 30.0, "mass": 5000.0,
                                     "frequency": 1.8, "damping_ratio": 0.01},
                           "walkers": [{"name": "a"}, {"name": "b", "start": {"x": -0.6, "lead": "left"}}],
                           "analysis": {"start": 4.0}, "output": {"rerun": False, "figures": False}})
    summary = run_scenario(parse_scenario(text), tmp_path, log=lambda m: None)
    block = summary.floor
    assert block.kind == "bridge" and block.point_x == 13.0
    assert block.response["rms_acceleration"] > 0.01
    assert set(block.walkers) == {"a", "b"} and "stride_order" in block.crowd


BRIDGE_CONT = {"name": "c", "kind": "sweep", "mode": "continuation",
               "base": {**PLATFORM, "name": "b", "duration": 4.0, "output": {"rerun": False, "figures": False},
                        "floor": {"type": "bridge", "start": -2.0, "length": 30.0, "mass": 3000.0,
                                  "frequency": 1.8, "damping_ratio": 0.01}},
               "vary": [{"path": "walkers.0.u0", "values": [5.5, 5.7]}],
               "continuation": {"hold": 6.0, "settle": 2.0, "down_to": 5.5}}


def _csv(path):
    import csv
    with open(path) as f:
        return list(csv.DictReader(f))


def test_a_continuation_holds_its_walkers_on_the_moving_floor_and_resumes_with_it(tmp_path):
    """(It was refused: continuation built its own system without the floor.) The first hold is
    the scenario's own run on the bridge; a run killed after a hold resumes to the same rows
    (the deck's state is in the snapshot)."""
    from entrain.analysis import gait
    from entrain.scenarios.build import build_system
    from entrain.scenarios.sweep import run_sweep

    run_sweep(parse_scenario(yaml.safe_dump(BRIDGE_CONT)), tmp_path / "whole")
    whole = _csv(tmp_path / "whole" / "rows.csv")
    assert [r["status"] for r in whole] == ["ok"] * 3
    on_bridge = build_system(parse_scenario(yaml.safe_dump(BRIDGE_CONT["base"])))
    on_bridge.run(8.0)
    first = gait.summary(on_bridge.walkers[0].trajectory, 5.0, 8.0)
    assert float(whole[0]["speed"]) == first.speed and float(whole[0]["stride_length"]) == first.stride_length
    assert np.abs(on_bridge.floor_record[:, 1]).max() > 1e-3  # the deck moved under it
    still = build_system(parse_scenario(yaml.safe_dump({**BRIDGE_CONT["base"], "floor": None})))
    still.run(8.0)
    assert gait.summary(still.walkers[0].trajectory, 5.0, 8.0).speed != first.speed
    run_sweep(parse_scenario(yaml.safe_dump(BRIDGE_CONT)), tmp_path / "resumed", limit=1)
    run_sweep(parse_scenario(yaml.safe_dump(BRIDGE_CONT)), tmp_path / "resumed")
    assert _csv(tmp_path / "resumed" / "rows.csv") == whole
