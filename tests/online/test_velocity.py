"""The policy's velocity features against the push environment's velocity (MuJoCo C backend)."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

from learners.velocity import push_velocity
from models import SceneConfig, build_scene
from mjx_tamp.env import PushEnv, task
from mjx_tamp.env.reference import push_actions, reference_instance


def test_features_match_the_environment_velocity():
    scene = build_scene(SceneConfig(n_objects=1, init_xy_m=((-0.3, 0.05),), random_yaw=False))
    instance = reference_instance(scene)
    env = PushEnv(scene)
    states = [env.reset(instance)]
    states += [env.step(a) for a in push_actions(scene, instance, 30, speed_m_per_step=0.004)]
    obs = jnp.asarray(np.stack([s.obs for s in states]))
    features = np.asarray(push_velocity(obs[:-1], obs[1:], task.CTRL_DT_S))
    velocity = np.stack([s.velocity for s in states[1:]])
    np.testing.assert_allclose(features[:, :3], velocity[:, :3], atol=1e-5)  # the same definition
    moved = np.asarray(obs[-1, 7:10] - obs[0, 7:10])
    assert np.linalg.norm(moved) > 0.03, "the fingers should push the object"
    # The object's are means over each step (the simulator's, taken at the step's end, are lower in
    # this stick-slip pushing); they add up to the object's displacement and turn.
    np.testing.assert_allclose(features[:, 3:6].sum(0) * task.CTRL_DT_S, moved, atol=1e-5)
    yaw = lambda q: 2 * np.arctan2(q[3], q[0])  # the block turns about z (it only wobbles about x, y)
    turned = yaw(np.asarray(obs[-1, 10:14])) - yaw(np.asarray(obs[0, 10:14]))
    assert abs(turned) > 0.02
    np.testing.assert_allclose(features[:, 8].sum() * task.CTRL_DT_S, turned, atol=2e-3)
