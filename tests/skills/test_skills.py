"""The skill library: the scripted push by default, a learned checkpoint closed loop in the executor."""

from __future__ import annotations

import jax
import mujoco
import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.env import task
from mjx_tamp.env.reference import reference_instance
from mjx_tamp.errors import MjxTampError
from mjx_tamp.skills import LearnedPolicy, LearnedPush, SkillLibrary
from planners.tiago.skills import PushRequest, ScriptedPush


def test_default_library_runs_the_scripted_push():
    assert SkillLibrary().push_factory() is ScriptedPush


@pytest.fixture
def push_start():
    scene = build_scene(SceneConfig(n_objects=1, init_xy_m=((-0.3, 0.05),), random_yaw=False))
    start = reference_instance(scene)
    model = scene.model()
    data = mujoco.MjData(model)
    data.qpos[:], data.ctrl[:] = start.qpos, start.ctrl
    mujoco.mj_forward(model, data)
    return model, data, start


def _policy(action):
    """A stand-in policy: a constant action; its carry counts calls."""
    return LearnedPolicy("const", 0, None, lambda params, obs, goal, carry, key: (np.asarray(action), carry + 1),
                         lambda shape=(): np.zeros(shape, np.int32))


def test_learned_push_acts_until_its_step_limit(push_start):
    model, data, start = push_start
    action = np.linspace(-0.5, 0.5, task.ACTION_DIM)
    skill = LearnedPush(_policy(action), key=jax.random.PRNGKey(0))
    skill.start(model, data, PushRequest("obj_0", start.p_world_goal, np.zeros((2, 7)), max_steps=3))
    actions = [skill.act(model, data) for _ in range(4)]
    assert [a is None for a in actions] == [False, False, False, True]
    np.testing.assert_allclose(actions[0], action)
    assert skill.carry == 3


def test_learned_push_stops_once_the_object_is_at_the_goal(push_start):
    model, data, start = push_start
    p_world_obj = data.body("obj_0").xpos.copy()
    skill = LearnedPush(_policy(np.zeros(task.ACTION_DIM)), key=jax.random.PRNGKey(0))
    skill.start(model, data, PushRequest("obj_0", p_world_obj + np.array([0.03, 0.0, 0.0]), np.zeros((2, 7))))
    assert skill.act(model, data) is None


def test_a_trained_run_pushes_inside_a_tamp_plan(tmp_path, toy_path):
    from learners import fit
    from planners import build_problem, solve
    from planners.tiago.executor import Executor
    from tests.learners.tiny import tiny_config

    run = tmp_path / "run"
    fit(tiny_config("bc-rnn", toy_path, seeds=2, epochs=1, checkpoint_every=1), run, progress=False)
    with pytest.raises(MjxTampError, match="seed index 2"):
        SkillLibrary(push=str(run), seed_index=2).push_factory()
    scene = build_scene(SceneConfig(n_objects=1, seed=3))
    plan = solve(build_problem(scene), budget_s=30.0)
    assert plan.solved
    result = Executor(scene, push_skill=SkillLibrary(push=str(run), seed_index=1).push_factory()).run(plan)
    assert "push" in result.skills
    push = result.pushes[-1]
    assert 1 <= push.steps <= 200 and np.isfinite(push.error_m)
