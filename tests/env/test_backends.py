"""MuJoCo C and MJX run the same task. Each jitted program here compiles once (about 20 s on CPU)."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.env import PushEnv, stack_instances
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.env.reference import push_actions, reference_instance
from mjx_tamp.errors import ActionError

# MJX (float32) against MuJoCo C (float64) over 20 control steps (1 s, 200 physics steps) of pushing.
# The robot tracks its targets to within 2 mm in both. The object drifts further apart: the two
# backends generate box-box and capsule-box contacts differently (a few tenths of a millimetre after the
# first contact, in float64 too), and sliding contact amplifies that.
EE_POS_TOL_M = 2e-3
OBJ_POS_TOL_M = 1e-2
QUAT_TOL = 0.15  # ~17 degrees of object yaw after 1 s of off-centre pushing (0.100 measured on an AVX2 CPU)
NO_CONTACT_TOL = 1e-4  # before the fingers reach the object the two agree to float32 precision

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def setup():
    scene = build_scene(SceneConfig(n_objects=1, init_xy_m=((-0.3, 0.05),), random_yaw=False))
    instance = reference_instance(scene)
    env = MjxPushEnv(scene)
    return scene, instance, env, jax.jit(env.reset), jax.jit(env.step)


def test_backends_agree_on_an_open_loop_push(setup):
    scene, instance, _, reset, step = setup
    actions = push_actions(scene, instance, 20, speed_m_per_step=0.003)
    cpu = PushEnv(scene)
    cpu_obs = [cpu.reset(instance).obs]
    cpu_obs += [cpu.step(a).obs for a in actions]
    state = reset(instance)
    mjx_obs = [np.asarray(state.task.obs)]
    for a in actions:
        state = step(state, jnp.asarray(a, dtype=jnp.float32))
        mjx_obs.append(np.asarray(state.task.obs))
    cpu_obs, mjx_obs = np.array(cpu_obs), np.array(mjx_obs)
    moved = np.linalg.norm(cpu_obs[-1, 7:10] - cpu_obs[0, 7:10])
    assert moved > 0.02, "the fingers should have pushed the object"
    diff = np.abs(cpu_obs - mjx_obs)
    first_touch = next(t for t in range(1, len(cpu_obs)) if np.linalg.norm(cpu_obs[t, 7:10] - cpu_obs[0, 7:10]) > 1e-3)
    assert first_touch >= 2 and diff[: first_touch - 1].max() < NO_CONTACT_TOL
    assert diff[:, 0:3].max() < EE_POS_TOL_M
    assert diff[:, 7:10].max() < OBJ_POS_TOL_M
    assert diff[:, np.r_[3:7, 10:14]].max() < QUAT_TOL
    assert not bool(state.task.failed)


def test_mjx_marks_non_finite_actions_failed_and_freezes(setup):
    _, instance, _, reset, step = setup
    state = step(reset(instance), jnp.zeros(7))
    bad = step(state, jnp.array([0.0, jnp.nan, 0, 0, 0, 0, 0]))
    assert bool(bad.task.failed)
    np.testing.assert_array_equal(np.asarray(bad.data.qpos), np.asarray(state.data.qpos))
    later = step(bad, jnp.ones(7))
    assert bool(later.task.failed) and np.all(np.isfinite(np.asarray(later.task.obs)))
    np.testing.assert_array_equal(np.asarray(later.data.qpos), np.asarray(state.data.qpos))


def test_mjx_freezes_a_diverged_simulation_as_failed(setup):
    _, instance, env, reset, step = setup
    state = step(reset(instance), jnp.zeros(7))
    o = env.layout.qvel_obj
    thrown = state.replace(data=state.data.replace(qvel=state.data.qvel.at[o].set(1e4)))  # finite, not physics
    bad = step(thrown, jnp.zeros(7))
    assert bool(bad.task.failed) and not bool(state.task.failed)
    np.testing.assert_array_equal(np.asarray(bad.data.qpos), np.asarray(state.data.qpos))


def test_mjx_freezes_an_object_that_left_the_table(setup):
    scene, instance, env, reset, step = setup
    off = instance.qpos.copy()
    off[env.layout.qpos_obj:env.layout.qpos_obj + 3] = [scene.table.center_xy[0], 1.5, scene.table.top_z - 0.1]
    state = reset(dataclasses.replace(instance, qpos=off))
    later = step(step(state, jnp.ones(7)), jnp.ones(7))
    assert bool(later.task.fallen) and not bool(later.task.failed)
    np.testing.assert_array_equal(np.asarray(later.data.qpos), np.asarray(state.data.qpos))


def test_mjx_rejects_wrong_action_shape(setup):
    _, instance, env, reset, _ = setup
    with pytest.raises(ActionError, match="shape"):
        env.step(reset(instance), jnp.zeros(6))


def test_vmapped_batch_matches_single_env(setup):
    scene, instance, env, reset, step = setup
    other = reference_instance(build_scene(SceneConfig(n_objects=1, init_xy_m=((-0.35, -0.1),), random_yaw=False)))
    action = jnp.asarray(push_actions(scene, instance, 1)[0], dtype=jnp.float32)
    batched = jax.jit(jax.vmap(lambda inst, a: env.step(env.reset(inst), a)))
    states = batched(stack_instances([instance, other]), jnp.stack([action, action]))
    single = step(reset(instance), action)
    np.testing.assert_allclose(np.asarray(states.task.obs[0]), np.asarray(single.task.obs), atol=1e-5)
    assert not np.allclose(np.asarray(states.task.obs[0]), np.asarray(states.task.obs[1]))
