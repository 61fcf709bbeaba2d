"""Every registered integrator (``walkers.integrators.INTEGRATORS``) meets one contract: its
tableau satisfies the order conditions up to its stated order, the engine's combination of
stages is the tableau's weighted sum (the hand-fused forms of rk4 and gill to the last bits),
the engine's step converges at that order on a smooth problem, and a walker stepped by it
walks the gait the default integrator gives."""

from __future__ import annotations

import math

import numpy as np
import pytest

from entrain.analysis import gait
from entrain.walkers import Walker, batch
from entrain.walkers.integrators import INTEGRATORS, NSTAGE, NTAB, TAB_A, TAB_B, TAB_C, Tableau
from entrain.walkers.layout import LANES, NAUX, NSTATE

W = LANES
METHODS = sorted(INTEGRATORS)

# the order conditions of an explicit Runge–Kutta method (Butcher), up to order 4
CONDITIONS = {
    1: [lambda a, b, c: b.sum() - 1.0],
    2: [lambda a, b, c: b @ c - 1 / 2],
    3: [lambda a, b, c: b @ c ** 2 - 1 / 3, lambda a, b, c: b @ (a @ c) - 1 / 6],
    4: [lambda a, b, c: b @ c ** 3 - 1 / 4, lambda a, b, c: (b * c) @ (a @ c) - 1 / 8,
        lambda a, b, c: b @ (a @ c ** 2) - 1 / 12, lambda a, b, c: b @ (a @ (a @ c)) - 1 / 24],
}


def _matrices(t: Tableau):
    p = t.packed()
    return p[TAB_A:TAB_A + NSTAGE], p[TAB_B], p[TAB_C]


@pytest.mark.parametrize("name", METHODS)
def test_tableau_meets_the_order_conditions_of_its_order(name):
    t = INTEGRATORS[name]
    assert t.name == name and 1 <= t.order <= 4 and t.doc
    a, b, c = _matrices(t)
    assert t.packed().shape == (NTAB, NSTAGE)
    assert np.allclose(a.sum(axis=1), c, atol=1e-15)  # stage times are the row sums
    assert np.all(np.triu(a) == 0.0)  # explicit
    for order in range(1, t.order + 1):
        for cond in CONDITIONS[order]:
            assert abs(cond(a, b, c)) < 1e-14, (name, order)


def _combination(name, kind_of, rng):
    """The engine's combine of random stage rows, and the tableau's weighted sum, for each stage
    input and the result (kind_of(method, s): the combine kind)."""
    t = INTEGRATORS[name]
    tab = t.packed()
    y = rng.normal(size=NSTATE * W)
    k = rng.normal(size=(NSTAGE, (NSTATE + NAUX) * W))
    h = 2.5e-4
    out = []
    for s, weights in [(s, tab[TAB_A + s]) for s in range(1, NSTAGE)] + [(NSTAGE, tab[TAB_B])]:
        kind = batch.result_kind(t.fused) if s == NSTAGE else batch.stage_kind(t.fused, s)
        got = np.empty(NSTATE * W)
        batch.combine(W, kind, h, y, k, got, tab)
        want = y + h * (weights[:min(s, NSTAGE)] @ k[:min(s, NSTAGE), :NSTATE * W])
        out.append((s, got, want, y))
    return out


@pytest.mark.parametrize("name", METHODS)
def test_the_engine_combines_the_stages_as_the_tableau_says(name):
    rng = np.random.default_rng(3)
    for s, got, want, y in _combination(name, None, rng):
        # the fused forms sum in another order: a few ulp of the increment h·sum, no more
        assert np.allclose(got - y, want - y, rtol=1e-13, atol=0.0), (name, s)
        if INTEGRATORS[name].fused == 0:
            assert np.array_equal(got, want), (name, s)  # generic: the tableau's sum, left to right


def _linear_step(name, A, y0, h, n):
    """n steps of y' = A y by the engine's combine (one lane: the ODE on the state rows of lane 0)."""
    t = INTEGRATORS[name]
    tab = t.packed()
    y = np.zeros(NSTATE * W)
    y[0:NSTATE * W:W] = y0
    k = np.zeros((NSTAGE, (NSTATE + NAUX) * W))
    src, y1 = np.zeros(NSTATE * W), np.zeros(NSTATE * W)
    for _ in range(n):
        for s in range(NSTAGE):
            if s == 0:
                src[:] = y
            else:
                batch.combine(1, batch.stage_kind(t.fused, s), h, y, k, src, tab)
            k[s, 0:NSTATE * W:W] = A @ src[0:NSTATE * W:W]
        batch.combine(1, batch.result_kind(t.fused), h, y, k, y1, tab)
        y[:] = y1
    return y[0:NSTATE * W:W]


@pytest.mark.parametrize("name", METHODS)
def test_the_engine_converges_at_the_stated_order(name):
    """A damped oscillator in every state slot (smooth: the walker's contacts and max(0, u) are not,
    and limit the order measured on a walk), integrated to t = 1 at h and h/2."""
    rng = np.random.default_rng(0)
    omega = rng.uniform(2.0, 6.0, NSTATE // 2)
    A = np.zeros((NSTATE, NSTATE))
    for i, w in enumerate(omega):
        A[2 * i, 2 * i + 1] = 1.0
        A[2 * i + 1, 2 * i] = -w * w
        A[2 * i + 1, 2 * i + 1] = -0.2
    y0 = rng.normal(size=NSTATE)
    lam, V = np.linalg.eig(A)
    exact = (V @ (np.exp(lam) * np.linalg.solve(V, y0))).real
    errs = [np.abs(_linear_step(name, A, y0, 1.0 / n, n) - exact).max() for n in (40, 80)]
    order = math.log2(errs[0] / errs[1])
    assert INTEGRATORS[name].order - 0.2 < order < INTEGRATORS[name].order + 0.6, (name, errs, order)


@pytest.fixture(scope="module")
def rk4_walk():
    return gait.summary(Walker().run(30.0), 15.0, 30.0)


@pytest.mark.parametrize("name", METHODS)
def test_a_walker_stepped_by_it_walks_the_default_gait(name, rk4_walk):
    g = gait.summary(Walker(method=name).run(30.0), 15.0, 30.0)
    assert g["speed"] == pytest.approx(rk4_walk["speed"], rel=2e-3), name
    assert g["stride_length"] == pytest.approx(rk4_walk["stride_length"], rel=2e-3), name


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
