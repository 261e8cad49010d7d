import numpy as np

from mjx_tamp.collect.demo import MAX_STEPS, STILL_M, finalize


def _push(n_moving: int, n_still: int):
    t = n_moving + n_still
    obs = np.zeros((t + 1, 14))
    obs[:, 7] = np.minimum(np.arange(t + 1), n_moving) * 0.004  # 4 mm per step, then at rest
    obs[:, 10] = 1.0
    return obs, np.full((t, 7), 0.1), np.zeros((t + 1, 5))


def test_prunes_at_the_step_the_object_stops_and_relabels_the_goal():
    ep = finalize(*_push(30, 20))
    assert len(ep["actions"]) == 30 and len(ep["object_pos"]) == 31
    np.testing.assert_allclose(ep["goal_pos"], np.tile(ep["object_pos"][-1], (31, 1)))
    assert ep["rewards"][-1] == 0.0 and np.all(np.diff(ep["rewards"]) > 0)


def test_discards_over_long_and_motionless_pushes():
    assert finalize(*_push(MAX_STEPS + 1, 0)) is None
    obs, actions, states = _push(10, 5)
    obs[:, 7] = 0.5 * STILL_M * np.arange(len(obs))  # slower than the threshold: never "moving"
    assert finalize(obs, actions, states) is None
