"""Stride-to-stride dynamics: the Lyapunov estimator on systems with known exponents, the
recurrence classifier, and the walker's gaits (period-1 default walk, period-2 window)."""

from pathlib import Path

import numpy as np
import pytest

from entrain.analysis import chaos
from entrain.scenarios.build import build_walkers
from entrain.scenarios.load import load_scenario
from entrain.walkers import Walker


def _rk4(f, y, T, dt):
    for _ in range(int(round(T / dt))):
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y = y + dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6
    return y


def _flow_lyapunov(f, y0, dt, n_iter=300, transient=0):
    return chaos.largest_lyapunov(lambda s: (_rk4(f, s, 0.5, dt), 0.5), lambda a, d: a + d,
                                  lambda a, b: b - a, np.asarray(y0, float), len(y0), 1e-8, n_iter, transient)[0]


def test_lyapunov_of_lorenz_system():
    lorenz = lambda y: np.array([10 * (y[1] - y[0]), y[0] * (28 - y[2]) - y[1], y[0] * y[1] - 8 / 3 * y[2]])
    assert _flow_lyapunov(lorenz, [1.0, 1.0, 20.0], 0.005, 400, transient=20) == pytest.approx(0.906, abs=0.06)


@pytest.mark.parametrize("zeta,omega", [(0.1, 2.0), (0.3, 1.0)])
def test_lyapunov_of_damped_oscillator(zeta, omega):
    osc = lambda y: np.array([y[1], -2 * zeta * omega * y[1] - omega**2 * y[0]])
    assert _flow_lyapunov(osc, [1.0, 0.0], 0.01, 200) == pytest.approx(-zeta * omega, abs=0.02)


def test_recurrence_period():
    n = np.arange(200)
    assert chaos.recurrence_period(1.0 + 0.01 * (n % 2)) == 2
    assert chaos.recurrence_period(1.0 + 0.01 * np.sin(2 * np.pi * n / 3)) == 3
    assert chaos.recurrence_period(np.full(200, 1.48)) == 1
    assert chaos.recurrence_period(1.0 + 0.01 * np.sin(2 * np.pi * n * (np.sqrt(5) - 1) / 2)) is None
    # near a 3:1 resonance: three values that slide 0.1 mm per cycle are not a period-3 gait
    drifting = 1.0 + 0.05 * np.sin(2 * np.pi * (n / 3 + 1e-4 * n))
    assert chaos.recurrence_period(drifting) is None
    assert chaos.recurrence_period(1.0 + 0.05 * np.sin(2 * np.pi * n / 3)) == 3


def test_default_walk_is_period_1_by_all_three_signals():
    w = Walker()
    w.run(20.0)
    d = chaos.gait_dynamics(w, transient=10.0, n_strides=60, lyapunov_strides=25)
    assert d.gait_class == "period-1" and d.period == 1
    mods = np.hypot(*np.array(d.floquet_multipliers).T)
    assert mods.max() < 1.0 and 0.3 < mods.max() < 0.4  # a free run forgets ~0.36 per stride
    assert d.leading_multiplier == mods.max()  # the sweep rows' column
    # the exponent is what the leading multiplier implies: ln|mu| per stride period (1.121 s)
    assert d.lyapunov_per_s == pytest.approx(np.log(mods.max()) / 1.121, abs=0.12)
    assert d.signals_agree


@pytest.fixture(scope="module")
def walk_section():
    """A standard walk after 20 s, and its section state at a right touchdown, at two dt."""
    base = Walker()
    base.run(20.0)
    out = {}
    for dt in (2.5e-4, 1e-4):
        w = base.clone(dt=dt, locate_events=True)
        w.run(5.0)
        out[dt] = (w, chaos.section_at_last_touchdown(w.trajectory))
    return out


def test_stride_map_is_smooth(walk_section):
    """The time to the next right touchdown along a line of section states 2e-5 long is a
    smooth function: no jumps from events meeting grid points or from rounding at contact
    (these once made it jump by ~4e-6 s at random and biased the Lyapunov exponent)."""
    w, z0 = walk_section[2.5e-4]
    idx = chaos.continuous_coordinates(w)
    d = np.random.default_rng(1).normal(size=len(idx))
    d /= np.linalg.norm(d)
    times = []
    for s in np.linspace(-1e-5, 1e-5, 21):
        z = z0.copy()
        z[idx] += s * d
        times.append(chaos._next_section(w, chaos._walker_state(z, w))[1])
    assert np.abs(np.diff(times, 2)).max() < 1e-9  # the slope here is ~1e-8 s per step


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_walker_lyapunov_independent_of_dt_and_separation(walk_section):
    """Benettin on the walker at two dt and two initial separations: the same exponent, and
    the one the leading Floquet multiplier implies (ln|mu| per stride)."""
    estimates = {}
    for dt, (w, z0) in walk_section.items():
        mu = chaos.floquet_multipliers(w, z0)
        implied = np.log(np.abs(mu[0])) / 1.121
        for d0 in (1e-4, 1e-6):
            estimates[dt, d0] = chaos.walker_lyapunov(w, z0, d0=d0, n_strides=40)[0]
            assert estimates[dt, d0] == pytest.approx(implied, abs=0.06)
    values = np.array(list(estimates.values()))
    assert np.ptp(values) < 0.02, estimates


EXAMPLES = Path(__file__).resolve().parents[1] / "scenarios" / "examples"


def _shipped_gait(name, **kw):
    """The walker of a shipped scenario run for its whole duration (>= 60 s past the change),
    then classified: 100 strides of recurrence after a further transient, multipliers, and
    the exponent."""
    scn = load_scenario(EXAMPLES / f"{name}.yaml")
    assert scn.duration >= 60.0
    w = build_walkers(scn)[0]
    w.run(scn.duration)
    assert w.running, w.trajectory.reason
    return chaos.gait_dynamics(w, **{"transient": 10.0, "n_strides": 100, "lyapunov_strides": 60, **kw})


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_period_2_window_knee_ankle_tau():
    """chaos_period2.yaml (knee/ankle tau raised to 0.062 s): period 2 by all three signals."""
    d = _shipped_gait("chaos_period2")
    assert d.status == "ok" and d.period == 2 and d.gait_class == "period-2" and d.signals_agree
    lo, hi = d.stride_length_range
    assert hi - lo > 0.1  # a real alternation (1.11 / 1.26 m)
    mods = np.hypot(*np.array(d.floquet_multipliers).T)
    assert mods.max() < 1.0
    # the exponent is what the 2-stride map's leading multiplier implies
    assert d.lyapunov_per_s == pytest.approx(np.log(mods.max()) / (2 * 1.163), abs=0.05)


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_quasi_periodic_window_on_flat_ground_at_low_u0():
    """chaos_low_u0.yaml (u0 lowered to 3.8): no period over 100 strides, exponent ~0."""
    d = _shipped_gait("chaos_low_u0")
    assert d.status == "ok" and d.period is None
    assert d.gait_class == "quasi-periodic" and abs(d.lyapunov_per_s) < chaos.LYAP_ZERO
    lo, hi = d.stride_length_range
    assert hi - lo > 0.02  # a modulated long/short alternation, not a converging period-1


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_quasi_periodic_gait_on_a_sinusoidal_floor():
    """sinusoid_quasiperiodic.yaml (2 cm, 4 m): the gait never repeats, the stride length
    follows the floor phase, and the exponent is ~0."""
    d = _shipped_gait("sinusoid_quasiperiodic")
    assert d.status == "ok" and d.period is None
    assert d.gait_class == "quasi-periodic" and abs(d.lyapunov_per_s) < chaos.LYAP_ZERO
    obs = np.array(d.stride_observables)
    phase = ((obs[:, 6] - 3.0) / 4.0) % 1.0
    order = np.argsort(phase)
    L = obs[order, 1]
    # a smooth function of the floor phase: neighbours in phase have neighbouring lengths
    assert np.abs(np.diff(L)).max() < 0.25 * np.ptp(L) and np.ptp(L) > 0.1


def test_classification_rules():
    assert chaos.classify(3, np.array([0.5, 0.1]), -0.06) == ("period-3", True)
    assert chaos.classify(2, np.array([1.2, 0.1]), -0.1) == ("period-2", False)  # a multiplier outside
    assert chaos.classify(1, np.array([0.9]), 0.3) == ("period-1", False)  # a clearly positive exponent
    assert chaos.classify(None, np.array([31.0]), 0.1) == ("chaotic", None)
    assert chaos.classify(None, np.array([0.9]), 0.01) == ("quasi-periodic", None)


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_period_3_locked_to_a_sinusoidal_floor():
    """sinusoid_period3.yaml (4 cm, wavelength 4.3 m = three strides): period 3 by all three
    signals, the floor phase at touchdown repeating with the strides."""
    d = _shipped_gait("sinusoid_period3")
    assert d.gait_class == "period-3" and d.signals_agree
    assert d.lyapunov_per_s < 0
    assert np.mean(np.array(d.stride_observables)[:, 1]) == pytest.approx(4.3 / 3, abs=2e-3)  # locked: 3 strides a wave


@pytest.mark.study  # (15-30 s of simulation: the full suite, not the fast loop)
def test_chaotic_gait_inside_the_floor_resonance():
    """sinusoid_chaotic.yaml (4 cm, 4.25 m): locked on average, never repeating, and a positive
    exponent well above the quasi-periodic band."""
    d = _shipped_gait("sinusoid_chaotic", lyapunov_strides=300)
    assert d.period is None and d.gait_class == "chaotic"
    assert d.lyapunov_per_s > 1.5 * chaos.LYAP_ZERO
    assert np.mean(np.array(d.stride_observables)[:, 1]) == pytest.approx(4.25 / 3, abs=5e-3)


def test_a_perturbed_copy_that_falls_is_reported_not_raised(monkeypatch):
    def falls(*a, **k):
        raise RuntimeError("a perturbed stride fell: the gait is not on a stable cycle here")

    monkeypatch.setattr(chaos, "floquet_multipliers", falls)
    w = Walker()
    w.run(10.0)
    d = chaos.gait_dynamics(w, transient=2.0, n_strides=12, dt=2.5e-4)
    assert d.status == "incomplete" and d.gait_class is None and "fell" in d.reason
    assert d.period == 1 and len(d.stride_observables) == 12
