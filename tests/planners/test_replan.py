"""Execution off plan: the retreat after a push that ends short, the observed state, planning from
it, and solving again after a push that leaves its block off plan."""

import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.errors import PlanningError
from planners import build_problem, solve
from planners.tiago.executor import Executor
from planners.tiago.replan import execute_with_replanning
from planners.tiago.skills import ScriptedPush
from planners.tiago.values import WorldState

FAST_SEED = 11  # a 1-block problem the solver settles in about a second (as in test_tiago)


class ShortPush(ScriptedPush):
    """The scripted push, stopped after the first quarter of its steps: the block ends off plan."""

    def start(self, model, data, request):
        super().start(model, data, request)
        self._actions = self._actions[: len(self._actions) // 4]


@pytest.fixture(scope="module")
def scene():
    return build_scene(SceneConfig(n_objects=1, n_pushable=1, seed=FAST_SEED))


@pytest.fixture(scope="module")
def plan(scene):
    plan = solve(build_problem(scene), budget_s=20)
    assert plan.solved, plan.reason
    return plan


def test_the_retreat_after_a_short_push_does_not_finish_the_push(scene, plan):
    executor = Executor(scene, push_skill=ShortPush)
    result = executor.run(plan)
    (push,) = result.pushes
    assert push.error_m > 0.1  # far short of the goal
    # returning to the planned push end first would sweep the block on to its goal
    assert not result.task_success
    # and the path home, planned around the block where it is, does not strike it (the fingers
    # rising along its face drag it a few mm)
    np.testing.assert_allclose(executor.block_frame("obj_0")[0], push.p_world_final, atol=5e-3)
    arm = executor.data.qpos[executor.arm_qpos]
    np.testing.assert_allclose(arm, plan.steps[-1].args["t2"].segments[1].path[-1], atol=0.05)  # home


def test_the_observed_initial_state_is_the_scenes(scene):
    executor = Executor(scene)
    executor.reset()
    state = executor.observed_state()
    start = build_problem(scene).values
    assert state.base.xy_yaw == pytest.approx(start["q0"].xy_yaw, abs=1e-9)
    assert state.base.torso == pytest.approx(start["q0"].torso, abs=1e-9)
    pose = state.poses["obj_0"]
    np.testing.assert_allclose(pose.p_world, start["pinit0"].p_world, atol=1e-6)
    assert pose.yaw == pytest.approx(start["pinit0"].yaw, abs=1e-6)


def test_a_tipped_or_fallen_block_is_no_state_to_plan_from(scene):
    executor = Executor(scene)
    executor.reset()
    adr = executor.obj_adr["obj_0"]
    executor.data.qpos[adr + 3:adr + 7] = (np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0)  # on its side
    with pytest.raises(PlanningError, match="obj_0 is not resting flat on the table"):
        executor.observed_state()
    executor.reset()
    executor.data.qpos[adr + 2] -= 1.0  # below the table top
    with pytest.raises(PlanningError, match="not resting flat"):
        executor.observed_state()


def test_a_state_without_every_block_is_a_clear_error(scene):
    executor = Executor(scene)
    executor.reset()
    state = executor.observed_state()
    with pytest.raises(PlanningError, match="no pose for obj_0"):
        build_problem(scene, state=WorldState(state.base, {}))


def test_without_replans_the_execution_is_open_loop(scene, plan):
    open_loop = Executor(scene, push_skill=ShortPush).run(plan)
    closed = execute_with_replanning(Executor(scene, push_skill=ShortPush), plan, budget_s=20, max_replans=0)
    assert closed.skills == open_loop.skills and closed.replans == 0
    np.testing.assert_array_equal(closed.pushes[0].p_world_final, open_loop.pushes[0].p_world_final)


def test_a_push_left_short_is_planned_again_and_finished(scene, plan):
    skills = iter([ShortPush(), ScriptedPush(), ScriptedPush(), ScriptedPush()])  # only the first push is short
    open_loop = Executor(scene, push_skill=ShortPush).run(plan)
    assert not open_loop.task_success  # a quarter of the push leaves the block outside the region
    closed = execute_with_replanning(Executor(scene, push_skill=lambda: next(skills)), plan, budget_s=20, max_replans=3)
    assert closed.replans >= 1 and not closed.replan_error
    assert len(closed.pushes) == closed.replans + 1
    assert closed.task_success, [p.error_m for p in closed.pushes]
    assert closed.skills[:3] == plan.skills and closed.skills.count("push") == len(closed.pushes)


def test_a_negative_number_of_replans_is_a_clear_error(scene, plan):
    with pytest.raises(PlanningError, match="max_replans is -1"):
        execute_with_replanning(Executor(scene), plan, budget_s=20, max_replans=-1)
