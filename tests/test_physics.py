"""Physics of the body: the fast kernel against the paper's Newton–Euler elimination, energy
conservation, constraint residuals, mirror symmetry."""

import numpy as np
import pytest

from entrain.walkers import Flat, Start, Walker, WalkerParams, kinematics, kernel, reference


def _random_params(rng):
    return WalkerParams().with_overrides(
        M=rng.uniform(30, 70), m1=rng.uniform(4, 10), l1=rng.uniform(0.4, 0.6),
        m2=rng.uniform(2, 6), l2=rng.uniform(0.45, 0.7),
        knee_stop=rng.choice(["b", "a", "printed"]),
        hip_viscosity=rng.choice(["angle", "linear", "off"]))


def test_kernel_matches_newton_euler_at_random_states():
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(1000):
        params = _random_params(rng)
        p = kernel.pack_params(params)
        y = np.zeros(kernel.NSTATE)
        y[0:2] = rng.uniform(-2, 2), rng.uniform(0.5, 1.2)
        y[2:6] = np.pi / 2 + rng.uniform(-1.2, 1.2, 4)
        y[6:12] = rng.uniform(-4, 4, 6)
        aux = np.concatenate([rng.uniform(-2000, 2000, 4), rng.uniform(-150, 150, 6)])
        ext = rng.uniform(-300, 300, 10)
        qdd = np.array(kernel.body_accelerations(y, aux, ext, p))
        fast = kinematics.accelerations(y[:6], y[6:12], qdd, params.body)
        x = kinematics.coordinates(y[:6], params.body)
        xd = kinematics.rates(y[:6], y[6:12], params.body)
        ref, _ = reference.newton_euler_accelerations(x, xd, aux[4:10], aux[:4], ext, params)
        worst = max(worst, np.linalg.norm(fast - ref) / np.linalg.norm(ref))
    assert worst < 1e-9, worst


def _energy(tr):
    b = tr.params.body
    x, xd = tr.x, tr.xd
    m = {0: b.M, 2: b.m1, 5: b.m1, 8: b.m2, 11: b.m2}
    kinetic = sum(0.5 * mass * (xd[:, i] ** 2 + xd[:, i + 1] ** 2) for i, mass in m.items())
    kinetic += 0.5 * b.I1 * (xd[:, 4] ** 2 + xd[:, 7] ** 2) + 0.5 * b.I2 * (xd[:, 10] ** 2 + xd[:, 13] ** 2)
    potential = sum(mass * b.g * x[:, i + 1] for i, mass in m.items())
    kk = tr.params.joints.kk
    for thigh, shank in ((4, 10), (7, 13)):  # the knee stop's spring kk f(q) stores ½ kk f(q)²
        potential += 0.5 * kk * np.maximum(x[:, thigh] - x[:, shank], 0.0) ** 2
    return kinetic + potential


def test_energy_conserved_in_passive_tumble():
    """Torques, damping and ground off: a 1 s tumble conserves total energy to 1e-3 J."""
    params = WalkerParams().with_overrides(
        b1=0.0, b2=0.0, bk=0.0, kg=0.0, bg=0.0, pfh=0.0, peh=0.0, pfk=0.0, pek=0.0, pfa=0.0, pea=0.0)
    w = Walker(params, dt=1e-4, fall_height=-1e9, record_interval=1e-4)
    w.state.y[6:12] = [0.8, 0.5, 3.0, -2.0, -1.0, 4.0]  # start tumbling, knees swinging
    tr = w.run(1.0)
    e = _energy(tr)
    assert tr.status == "ok"
    assert np.ptp(tr.x[:, 1]) > 1.0  # it really fell a long way
    assert (tr.x[:, 4] - tr.x[:, 10]).max() > 0.005  # the knee stop's spring was engaged
    assert np.abs(e - e[0]).max() < 1e-3, np.abs(e - e[0]).max()


def test_energy_check_sees_dissipation():
    """The same tumble with the knee damping on loses energy (the check is not blind)."""
    params = WalkerParams().with_overrides(b1=0.0, kg=0.0, bg=0.0, pfh=0.0, peh=0.0, pfk=0.0,
                                           pek=0.0, pfa=0.0, pea=0.0)
    w = Walker(params, dt=1e-4, fall_height=-1e9, record_interval=1e-3)
    w.state.y[6:12] = [0.8, 0.5, 3.0, -2.0, -1.0, 4.0]
    e = _energy(w.run(1.0))
    assert e[-1] < e[0] - 1.0


def test_reduced_coordinates_keep_joints_together(standard_walk):
    """Over the whole 120 s walk the 14 coordinates satisfy the joint constraints (reduced
    coordinates: no drift by construction)."""
    assert standard_walk.residual.max() < 1e-12


def test_reference_formulation_walks_the_same_with_small_residual():
    """The paper's 14-coordinate formulation, integrated with Baumgarte (α = 20/s), keeps the
    joints within 1e-4 m and follows the fast kernel's walk."""
    duration = 1.5
    t, z = reference.simulate_reference(WalkerParams(), Flat(), Start(), duration)
    params = WalkerParams()
    residual = np.abs(kinematics.constraint_residual(z[:, :14], params.body)).max()
    assert residual < 1e-4
    tr = Walker(record_interval=2.5e-4).run(duration)
    n = min(len(tr.t), len(t))
    assert np.allclose(tr.t[:n], t[:n])
    np.testing.assert_allclose(tr.x[:n, :2], z[:n, :2], atol=2e-3)  # hip within 2 mm
    np.testing.assert_allclose(tr.x[:n, [4, 7, 10, 13]], z[:n, [4, 7, 10, 13]], atol=5e-3)


def test_mirror_symmetry_other_leg_in_front():
    """Starting with the left leg in front is the mirror image of starting with the right:
    legs (and their neurons) swapped, the same motion."""
    right = Walker(start=Start(lead="right")).run(8.0)
    left = Walker(start=Start(lead="left")).run(8.0)
    swap_q = [0, 1, 3, 2, 5, 4]
    np.testing.assert_allclose(left.q[:, swap_q], right.q, atol=1e-6)
    swap_neurons = [2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9]
    np.testing.assert_allclose(left.u[:, swap_neurons], right.u, atol=1e-6)


def test_kernel_synapses_match_the_weight_matrix():
    """The kernel's written-out synaptic sums equal W·y with W listed as in docs/model.md."""
    rng = np.random.default_rng(3)
    params = WalkerParams().with_overrides(a1=0, a2=0, a3=0, a4=0, a5=0, a6=0, a7=0, a8=0,
                                           w_fe=-2.2, w_rl=-0.7, w_hka=-1.3)
    p = kernel.pack_params(params)
    W = kernel.weight_matrix(params)
    assert (W != 0).sum() == 24  # 12 flexor-extensor, 4 left-right, 8 hip-to-distal
    tau = np.r_[[params.neural.tau_hip] * 4, [params.neural.tau_knee_ankle] * 8]
    for _ in range(20):
        y = np.zeros(kernel.NSTATE)
        y[1] = 5.0  # far above the floor
        y[2:6] = np.pi / 2
        y[12:36] = rng.normal(0, 1, 24)
        drive = rng.uniform(4, 7, 12)
        dy, aux = np.empty(kernel.NSTATE), np.empty(kernel.NAUX)
        kernel.rhs(y, p, drive, np.zeros(10), np.zeros(4), np.zeros(2, np.int64), dy, aux)
        u, v = y[12:24], y[24:36]
        expected = (-u + W @ np.maximum(u, 0) - params.neural.beta * v + drive) / tau
        np.testing.assert_allclose(dy[12:24], expected, rtol=1e-12, atol=1e-12)


def test_terrain_shapes():
    from entrain.walkers import Bumps, Profile, Sinusoid, Slope

    assert Slope(0.05).height(2.0) == pytest.approx(0.1) and Slope(0.05).height(-2.0) == pytest.approx(-0.1)
    assert Slope(0.05, start=3.0).height(2.0) == 0.0 and Slope(0.05, start=3.0).height(5.0) == pytest.approx(0.1)
    assert Sinusoid(0.1, 2.0).height(0.5) == pytest.approx(0.1) and Sinusoid(0.1, 2.0).height(-0.5) == pytest.approx(-0.1)
    assert Sinusoid(0.1, 2.0, start=1.0).height(0.5) == 0.0 and Sinusoid(0.1, 2.0, start=1.0).height(1.5) == pytest.approx(0.1)
    p = Profile(((0.0, 0.0), (2.0, 1.0)))
    assert p.height(1.0) == pytest.approx(0.5) and p.height(-1.0) == 0.0 and p.height(3.0) == 1.0
    b = Bumps(0.02, 0.5, seed=3)
    h = b.height(np.linspace(0, 50, 2001))
    assert h.min() >= 0 and 0.01 < h.max() <= 0.02 and np.array_equal(h, Bumps(0.02, 0.5, seed=3).height(np.linspace(0, 50, 2001)))
    assert not np.array_equal(h, Bumps(0.02, 0.5, seed=4).height(np.linspace(0, 50, 2001)))
