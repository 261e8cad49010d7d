"""Execution off plan: the retreat after a push that ends short, the observed state, planning from
it, and solving again after a push that leaves its block off plan."""

import mujoco
import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.errors import PlanningError
from planners import build_problem, solve
from planners.geometry.frames import FACES_UP, R_from_quat, quat_of, rot_z
from planners.tiago.executor import ON_PLAN_TOL_M, ExecutionResult, Executor, tipped_by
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


def test_the_retreat_goes_round_a_block_the_push_left_off_plan():
    scene = build_scene(SceneConfig(n_objects=1, n_pushable=1, seed=1_000_049))  # problem 46 of the 1-block set
    plan = solve(build_problem(scene), budget_s=20)
    assert plan.solved, plan.reason
    executor = Executor(scene)
    result = executor.run(plan)
    (push,) = result.pushes
    assert push.success and push.error_m > ON_PLAN_TOL_M  # near the goal, but not where the plan's retreat expects it
    # the plan's retreat, and a path home planned around the block without the transit clearance, tipped it over
    np.testing.assert_array_equal(executor.resting_pose("obj_0").rest, np.eye(3))
    assert result.task_success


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


def _lay_down(executor, quat, z_m):
    """Block obj_0 put at its place turned by `quat`, its centre at `z_m`, then left to settle."""
    executor.reset()
    adr = executor.obj_adr["obj_0"]
    executor.data.qpos[adr + 2] = z_m
    executor.data.qpos[adr + 3:adr + 7] = quat
    mujoco.mj_forward(executor.model, executor.data)
    mujoco.mj_step(executor.model, executor.data, nstep=50)


def test_a_block_tipped_onto_a_side_is_planned_from_as_it_lies(scene):
    executor = Executor(scene)
    _lay_down(executor, (np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0), scene.table.top_z + 0.035)  # body y up
    pose = executor.observed_state().poses["obj_0"]
    np.testing.assert_array_equal(pose.rest, FACES_UP[(1, 1.0)])
    assert pose.p_world[2] == pytest.approx(scene.table.top_z + 0.035)  # half the 7 cm side
    plan = solve(build_problem(scene, state=executor.observed_state()), budget_s=20)
    assert plan.solved, plan.reason
    result = ExecutionResult()
    for step in plan.steps:
        executor.step(step, result)
    executor.finish(result)
    (push,) = result.pushes
    assert result.task_success and push.success and not push.tipped, (push.error_m, push.tilt_rad)


def test_a_leaning_or_fallen_block_is_no_state_to_plan_from(scene):
    executor = Executor(scene)
    executor.reset()
    adr = executor.obj_adr["obj_0"]
    executor.data.qpos[adr + 3:adr + 7] = (np.cos(0.25), np.sin(0.25), 0.0, 0.0)  # leaning 0.5 rad
    with pytest.raises(PlanningError, match="obj_0 is not resting on a face on the table"):
        executor.observed_state()
    executor.reset()
    executor.data.qpos[adr + 2] -= 1.0  # below the table top
    with pytest.raises(PlanningError, match="not resting on a face"):
        executor.observed_state()


def test_a_block_turned_onto_another_face_is_off_plan(scene, plan):
    push = plan.steps[-1]
    executor = Executor(scene)
    executor.reset()
    planned = push.args["p2"]
    adr = executor.obj_adr["obj_0"]
    executor.data.qpos[adr:adr + 3] = planned.p_world
    executor.data.qpos[adr + 3:adr + 7] = quat_of(rot_z(planned.yaw + 0.5 * np.pi))  # standing, a quarter turn round
    assert executor.rests_as_planned(planned)
    executor.data.qpos[adr + 3:adr + 7] = quat_of(rot_z(planned.yaw + 0.2))
    assert not executor.rests_as_planned(planned)  # turned 0.2 rad
    executor.data.qpos[adr + 3:adr + 7] = (0.0, 1.0, 0.0, 0.0)  # upside down, where the plan put it
    assert not executor.rests_as_planned(planned)


def test_the_tilt_of_a_push_is_measured_from_the_axis_that_was_up():
    assert tipped_by(np.eye(3), rot_z(0.4)) == pytest.approx(0.0, abs=1e-9)
    on_side = R_from_quat(np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0]))
    assert tipped_by(np.eye(3), on_side) == pytest.approx(np.pi / 2)
    assert tipped_by(on_side, on_side @ rot_z(1.0)) == pytest.approx(1.0)  # turned 1 rad about its body z, a level axis
    assert tipped_by(on_side, rot_z(1.0) @ on_side) == pytest.approx(0.0, abs=1e-9)  # turned about world up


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
