"""Push trajectories from chosen instances, on MuJoCo C and (slow: one MJX compile) MJX."""

import jax
import numpy as np
import pytest

from mjx_tamp.evaluate.instances import reference_instances
from mjx_tamp.render.errors import RenderError
from mjx_tamp.render.rollout_trace import scripted, trace_rollouts

HORIZON = 4


@pytest.fixture(scope="module")
def instances():
    return reference_instances(3, seed=1, horizon=HORIZON)


def _trace(instances, indices, backend):
    policy, params = scripted(instances)
    return trace_rollouts(instances, indices, policy, params, jax.random.PRNGKey(0), HORIZON, backend)


def test_mujoco_trajectories_start_at_their_instances(instances):
    trajectories = _trace(instances, [2, 0], "mujoco")
    assert len(trajectories) == 2
    for trajectory, i in zip(trajectories, [2, 0]):
        assert trajectory.qpos.shape == (HORIZON + 1, instances.qpos.shape[1])
        assert trajectory.at_goal.shape == (HORIZON + 1,)
        np.testing.assert_allclose(trajectory.qpos[0], instances.qpos[i])
        assert np.abs(trajectory.qpos[-1] - trajectory.qpos[0]).max() > 1e-3, "the arm moved"
        np.testing.assert_allclose(trajectory.p_world_goal_marker[:2], instances.p_world_goal[i, :2])
    assert not np.allclose(trajectories[0].qpos, trajectories[1].qpos)


def test_instances_out_of_range_are_refused(instances):
    with pytest.raises(RenderError, match="indices 0..2"):
        _trace(instances, [1, 3], "mujoco")


@pytest.mark.slow
def test_mjx_and_mujoco_trace_the_same_motion(instances):
    mjx = _trace(instances, [0, 1], "mjx")
    cpu = _trace(instances, [0, 1], "mujoco")
    o = instances.scene().model().joint("obj_0_joint").qposadr[0]
    for a, b in zip(mjx, cpu):
        assert a.qpos.shape == b.qpos.shape
        np.testing.assert_allclose(a.qpos[0], b.qpos[0], atol=1e-6)
        # 0.2 s: the arm follows the same targets; the block, just touched, turns differently by a degree or so
        np.testing.assert_allclose(a.qpos[:, :o + 3], b.qpos[:, :o + 3], atol=2e-3)
        np.testing.assert_allclose(a.qpos[:, o + 3:o + 7], b.qpos[:, o + 3:o + 7], atol=0.03)
