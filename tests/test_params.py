"""Bad parameters raise errors that name the parameter."""

import pytest

from entrain.walkers import ParameterError, Walker, WalkerParams, validate


@pytest.mark.parametrize("name,value", [("M", -1.0), ("m1", 0.0), ("l1", -0.5), ("l2", 0.0),
                                        ("m2", -4.0), ("tau_hip", 0.0), ("kg", -1.0), ("u0", float("nan"))])
def test_bad_parameter_names_it(name, value):
    with pytest.raises(ParameterError, match=name):
        WalkerParams().with_overrides({name: value})


@pytest.mark.parametrize("dt", [0.0, -2.5e-4, 0.01])
def test_bad_dt(dt):
    with pytest.raises(ParameterError, match="dt"):
        Walker(dt=dt)


def test_unknown_parameter():
    with pytest.raises(ParameterError, match="unknown parameter 'l3'"):
        WalkerParams().with_overrides(l3=1.0)


def test_oscillation_condition_checked_when_asked():
    # 1 + tau/tau' < 2 fails for tau = tau' (1 + 1 = 2 is not < 2)
    p = WalkerParams().with_overrides(tau_knee_ankle=0.3)
    validate(p)  # not asked: fine
    with pytest.raises(ParameterError, match="tau_knee_ankle"):
        validate(p, check_oscillation=True)
    with pytest.raises(ParameterError, match="tau_hip"):
        validate(WalkerParams().with_overrides(beta=0.5), check_oscillation=True)
    validate(WalkerParams(), check_oscillation=True)  # the published values oscillate


def test_overrides_keep_inertia_consistent():
    p = WalkerParams().with_overrides(l1=0.52)
    assert p.body.I1 == pytest.approx(7.0 * 0.52**2 / 12)
    assert WalkerParams.names().count("u0") == 1 and "a8" in WalkerParams.names()
