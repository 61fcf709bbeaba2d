"""A batch kept across runs (``walkers.walker.Batch``, ``coupling.system.CoupledBatch``): many
short runs give the numbers of one long run, and what a walker reports (state, trajectory,
coupling signals) is up to date whenever it is read, however it was changed in between."""

import numpy as np

from entrain.coupling import CoupledSystem, Coupling
from entrain.walkers import Push, Start, Walker
from entrain.walkers.walker import Batch


def _pair():
    return [Walker(name="a", pushes=[Push("trunk", (30.0, 0.0), 0.4, 0.1)]), Walker(name="b", start=Start(x=-0.4))]


def test_many_short_runs_equal_one_run_and_state_is_current_when_read():
    one, many = CoupledSystem(_pair(), Coupling(start=0.2)), CoupledSystem(_pair(), Coupling(start=0.2))
    one.run(1.0)
    for k in range(100):
        many.run(0.01)
        if k == 37:  # read mid-way: the walker's state is the lane's, its trajectory complete
            w = many.walkers[0]
            assert abs(w.state.t - 0.38) < 1e-12 and abs(w.trajectory.t[-1] - 0.375) < 1e-12
    for w1, w2 in zip(one.walkers, many.walkers):
        np.testing.assert_array_equal(w1.state.y, w2.state.y)
        np.testing.assert_array_equal(w1.trajectory.rows, w2.trajectory.rows)
        np.testing.assert_array_equal(w1.trajectory.event_rows, w2.trajectory.event_rows)
    for n in one.names:
        np.testing.assert_array_equal(one.signals[n], many.signals[n])


def test_a_walker_changed_or_run_elsewhere_between_runs_is_reloaded():
    ref = Walker()
    ref.run(0.3)
    ref.run(0.2)
    w = Walker()
    batch = Batch([w])
    batch.run(0.3)
    w.run(0.1)  # run alone meanwhile (another batch took it)
    w.state = ref.state.copy()  # and given another state (t = 0.5)
    batch.run(0.1)
    assert abs(w.state.t - 0.6) < 1e-12
    ref.run(0.1)
    np.testing.assert_array_equal(w.state.y, ref.state.y)
    assert len(w.trajectory.rows) == 60 + 20 + 20  # 0.3 s + 0.1 s + 0.1 s at 5 ms: nothing lost


def test_a_fall_in_a_kept_batch_is_a_result_with_its_time_and_reason():
    fallen = Walker(start=Start(spread=0.45))
    other = Walker(start=Start(x=1.0))
    batch = Batch([fallen, other])
    for _ in range(200):
        batch.run(0.01)
    assert fallen.trajectory.status == "fell" and "above the floor" in fallen.trajectory.reason
    assert fallen.trajectory.t[-1] == fallen.trajectory.fall_time < 2.0
    assert other.running and abs(other.state.t - 2.0) < 1e-12 and len(other.trajectory.rows) == 400
