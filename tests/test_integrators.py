"""The integrators on a walker: every registered one walks the default integrator's gait; a
bad tableau is refused by name; the method names are the registry. (Their contract — order
conditions, the engine's combination, convergence order — is in tests/test_registries.py.)"""

from __future__ import annotations

import math

import pytest

from entrain.analysis import gait
from entrain.walkers import Walker
from entrain.walkers.integrators import INTEGRATORS, Tableau

METHODS = sorted(INTEGRATORS)

@pytest.fixture(scope="module")
def rk4_walk():
    return gait.summary(Walker().run(30.0), 15.0, 30.0)


@pytest.mark.parametrize("name", METHODS)
def test_a_walker_stepped_by_it_walks_the_default_gait(name, rk4_walk):
    g = gait.summary(Walker(method=name).run(30.0), 15.0, 30.0)
    assert g.speed == pytest.approx(rk4_walk.speed, rel=2e-3), name
    assert g.stride_length == pytest.approx(rk4_walk.stride_length, rel=2e-3), name


def test_a_bad_tableau_is_refused_with_its_name():
    with pytest.raises(ValueError, match="integrator 'x': a must hold rows"):
        Tableau("x", ((0.5,), (0.5,), (0.0, 0.0, 1.0)), (0.25,) * 4, 4, "bad")
    with pytest.raises(ValueError, match="integrator 'y': b must hold 4 weights"):
        Tableau("y", ((0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)), (0.5, 0.5), 2, "bad")
    with pytest.raises(ValueError, match="integrator 'z': weights must be finite"):
        Tableau("z", ((math.nan,), (0.0, 0.5), (0.0, 0.0, 1.0)), (0.25,) * 4, 1, "bad")


def test_the_method_names_are_the_registry():
    from entrain.walkers.fields import ParameterError
    with pytest.raises(ParameterError, match="rk38"):  # the choices listed in the message
        Walker(method="euler")
