"""Instances where the outcome is known: a short push toward a goal on the push line (reachable),
and the same start with a goal far off to the side (not reachable by that push)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.env.reference import push_actions, reference_instance
from mjx_tamp.evaluate.instances import EvalInstances

HORIZON = 30


@pytest.fixture(scope="session")
def known_instances() -> EvalInstances:
    config = SceneConfig(n_objects=1, init_xy_m=((-0.3, 0.05),), random_yaw=False)
    scene = build_scene(config)
    start = reference_instance(scene)
    p_obj = np.asarray(scene.objects[0].p_world_init)
    direction = start.p_world_goal - p_obj
    direction[2] = 0.0
    direction /= np.linalg.norm(direction)
    near = p_obj + 0.07 * direction  # the push below moves the block about this far
    far = p_obj + 0.3 * np.array([-direction[1], direction[0], 0.0])
    steps = 22
    actions = np.zeros((HORIZON, 7))
    actions[:steps] = push_actions(scene, start, steps, speed_m_per_step=0.005)
    return EvalInstances(
        qpos=np.stack([start.qpos, start.qpos]), ctrl=np.stack([start.ctrl, start.ctrl]),
        p_world_goal=np.stack([near, far]), scripted_actions=np.stack([actions, actions]),
        scripted_steps=np.array([steps, steps]), scene_config=config, source="tests",
    )


@pytest.fixture
def instance_file(tmp_path, known_instances):
    return known_instances.save(tmp_path / "instances.npz")


def broken(instances: EvalInstances, **changes) -> EvalInstances:
    return dataclasses.replace(instances, **changes)
