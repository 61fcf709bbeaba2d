"""The stair-step terrain: one class and a registry entry in walkers/terrain.py; the scenario
schema, its validation and the kernel follow from it."""

import numpy as np
import pytest

from entrain.scenarios.load import ScenarioError, parse_scenario
from entrain.walkers import ParameterError, Walker, WalkerParams
from entrain.walkers.terrain import Steps


def test_treads_are_level_and_risers_climb_one_rise_over_edge_metres():
    s = Steps(rise=0.02, run=0.5, count=3, start=1.0, edge=0.01)
    treads = [0.0, 0.0, 0.02, 0.02, 0.04, 0.04, 0.06, 0.06]
    xs = [-5.0, 0.98, 1.0, 1.48, 1.5, 1.98, 2.0, 9.0]  # before, tread ends, after the last step
    np.testing.assert_allclose(s.height(np.array(xs)), treads, atol=1e-15)
    np.testing.assert_allclose(s.height(0.995), 0.01)  # half way up the first riser
    x = np.linspace(0.0, 3.0, 30001)
    assert np.all(np.abs(np.diff(s.height(x))) <= 0.02 * 1e-4 / 0.01 + 1e-12)  # no jump anywhere
    down = Steps(rise=-0.03, run=0.4, count=2, start=0.0)
    np.testing.assert_allclose(down.height(np.array([-1.0, 0.2, 0.6, 5.0])), [0.0, -0.03, -0.06, -0.06])


def test_bad_values_name_the_field():
    with pytest.raises(ParameterError, match="edge must be < run"):
        Steps(rise=0.02, run=0.5, edge=0.5)
    with pytest.raises(ParameterError, match="run"):
        Steps(rise=0.02, run=0.0)
    with pytest.raises(ParameterError, match="rise"):
        Steps(rise=float("nan"), run=0.5)


def test_scenario_files_take_the_new_terrain_from_the_registry():
    ok = parse_scenario("name: s\nduration: 5\nterrain: {type: steps, rise: 0.02, run: 0.5}\nwalkers: [{name: a}]\n")
    assert ok.terrain.type == "steps"
    with pytest.raises(ScenarioError) as e:
        parse_scenario("name: s\nduration: 5\nterrain:\n  type: steps\n  rise: 0.02\n  run: -1\nwalkers: [{name: a}]\n",
                       "stairs.yaml")
    assert e.value.problems == ["stairs.yaml:6: terrain.run: must be > 0, got -1.0"]


def test_the_walker_climbs_and_descends_two_centimetre_steps():
    """u0 6.5 (a stronger drive, as for slopes): 20 steps of 2 cm every 0.75 m, up and down."""
    for rise in (0.02, -0.02):
        stairs = Steps(rise=rise, run=0.75, count=20, start=6.0)
        tr = Walker(WalkerParams(u0=6.5), terrain=stairs).run(25.0)
        assert tr.status == "ok", tr.reason
        hip_x = tr.q[-1, 0]
        assert hip_x > 6.0 + 20 * 0.75  # past the last riser, on the top (or bottom) landing
        assert stairs.height(hip_x) == pytest.approx(20 * rise)
