import dataclasses

import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.env import PushEnv, home_instance, task
from mjx_tamp.errors import ActionError


def _yaw_quat(yaw):
    return np.array([np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])


def test_base_frame_transforms_invert_the_base_pose():
    base = np.array([-1.0, 0.5, np.pi / 2])
    p_world = np.array([-1.0, 1.5, 0.7])  # 1 m along the base's heading (world +y)
    np.testing.assert_allclose(task.world_to_base_point(np, base, p_world), [1.0, 0.0, 0.7], atol=1e-12)
    q = task.world_to_base_quat(np, base, _yaw_quat(np.pi / 2 + 0.3))
    np.testing.assert_allclose(q, _yaw_quat(0.3), atol=1e-12)


def test_quaternions_are_canonical_and_rotate_like_matrices():
    q = -_yaw_quat(0.4)
    assert task.canonical_quat(np, q)[0] > 0
    # Gripper pointing down (w = 0): the sign follows the reference, not float noise in w.
    down = np.array([1e-9, -0.8, -0.6, 0.0])
    np.testing.assert_allclose(task.canonical_quat(np, down, task.Q_REF_EE), [-1e-9, 0.8, 0.6, 0.0])
    np.testing.assert_allclose(task.canonical_quat(np, -down, task.Q_REF_EE), [-1e-9, 0.8, 0.6, 0.0])
    v = np.array([1.0, 0.0, 0.0])
    np.testing.assert_allclose(task.quat_rotate(np, _yaw_quat(np.pi / 2), v), [0, 1, 0], atol=1e-12)


def test_reward_and_success_use_the_5cm_radius():
    obs = np.zeros(14)
    obs[7:10] = [0.5, 0.0, 0.7]
    assert task.is_success(np, obs, np.array([0.5, 0.049, 0.7]))
    assert not task.is_success(np, obs, np.array([0.5, 0.051, 0.7]))
    assert task.dense_reward(np, obs, np.array([0.5, 0.03, 0.7])) == pytest.approx(-0.03)
    assert task.sparse_reward(np, obs, np.array([0.5, 0.2, 0.7])) == -1.0


def test_arm_targets_are_bounded_per_step_and_by_joint_range():
    low, high = np.full(7, -1.0), np.full(7, 1.0)
    new = task.arm_targets(np, np.array([0.99, 0.99, 0, 0, 0, 0, 0.5]), np.array([5.0, -5.0, 0, 0, 0, 0, 0.5]), low, high)
    np.testing.assert_allclose(new[:2], [1.0, 0.99 - task.MAX_DQ_RAD])
    np.testing.assert_allclose(new[6], 0.5 + 0.5 * task.MAX_DQ_RAD)


def test_cpu_env_rejects_bad_actions_and_reports_a_finite_state():
    scene = build_scene(SceneConfig(n_objects=2, seed=1))
    env = PushEnv(scene)
    state = env.reset(home_instance(scene))
    assert state.obs.shape == (14,) and state.goal.shape == (3,) and state.velocity.shape == (9,)
    with pytest.raises(ActionError, match="shape"):
        env.step(np.zeros(6))
    with pytest.raises(ActionError, match="non-finite"):
        env.step(np.array([0, 0, np.nan, 0, 0, 0, 0]))
    for _ in range(5):
        state = env.step(np.full(7, 0.5))
    assert state.t == 5 and np.all(np.isfinite(state.obs)) and not state.failed
    assert np.linalg.norm(state.velocity[:3]) > 0.01  # the arm moved


def test_cpu_env_freezes_a_fallen_object_and_flags_a_diverged_one():
    scene = build_scene(SceneConfig(n_objects=1, seed=1))
    env = PushEnv(scene)
    start = home_instance(scene)
    o = env.layout.qpos_obj
    off = start.qpos.copy()
    off[o:o + 3] = [scene.table.center_xy[0], 1.5, scene.table.top_z - 0.1]
    fallen = env.reset(dataclasses.replace(start, qpos=off))
    frozen = env.data.qpos.copy()
    state = env.step(np.ones(7))
    assert state.fallen and not state.failed and state.t == 1
    np.testing.assert_array_equal(env.data.qpos, frozen)
    np.testing.assert_array_equal(state.obs, fallen.obs)
    env.reset(start)
    env.data.qvel[env.layout.qvel_obj] = 1e4  # finite, but no motion of this task
    assert env.step(np.zeros(7)).failed
