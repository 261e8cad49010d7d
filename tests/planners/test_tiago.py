"""The TIAGo domain end to end: world queries, streams, a solved 1-block problem, execution in
MuJoCo, bad input."""

import dataclasses
import itertools

import numpy as np
import pytest

from models import SceneConfig, build_scene
from models.scene import RegionSpec
from mjx_tamp.errors import PlanningError
from planners import build_problem, solve
from planners.geometry.base_motion import is_diff_drive_feasible
from planners.geometry.frames import wrap_angle
from planners.geometry.push_motion import MAX_DQ_RAD, MAX_PUSH_STEPS
from planners.plan import Step
from planners.tiago.executor import ExecutionResult, Executor
from planners.tiago.values import BaseConf, BaseTraj

FAST_SEED = 11  # a 1-block problem the solver settles in about a second


@pytest.fixture(scope="module")
def scene():
    return build_scene(SceneConfig(n_objects=1, n_pushable=1, seed=FAST_SEED))


@pytest.fixture(scope="module")
def solved(scene):
    problem = build_problem(scene)
    return problem, solve(problem, budget_s=20)


def test_world_sees_the_table_and_not_the_start(scene):
    world = build_problem(scene).context
    start = world.base_init
    assert world.robot_ok(start, world.home_arm, 0.045)
    assert not world.base_ok(np.array([0.0, 0.0, 0.0]), start.torso)  # base inside the table
    assert not world.base_ok(np.array([-0.72, 0.0, 0.0]), start.torso)  # base against its edge


def test_streams_sample_goals_in_the_region_and_grasps_under_the_palm(scene):
    problem = build_problem(scene)
    fns, p_init = problem.stream_fns, problem.values["pinit0"]
    goals = fns["sample-push-goal"]("obj_0", p_init, "region")
    for _ in range(10):
        out = next(goals)
        if out is not None:
            assert scene.region.contains_xy(out[0].p_world[:2], scene.objects[0].size_m[:2])
            assert out[0].yaw == p_init.yaw
    world = problem.context
    (grasp,) = next(fns["sample-grasp"]("obj_0"))
    depth = 0.5 * scene.objects[0].size_m[2] - grasp.T_obj_ee[2, 3]
    assert 0.0 < depth < -world.gripper.palm_front_m  # palm stays above the block's top


def test_a_block_half_a_metre_from_every_table_edge_gets_a_push_goal_that_ik_reaches():
    scene = build_scene(SceneConfig(n_objects=1, n_pushable=1, seed=48))  # block at x = 0.01, y = 0.24 m
    edge_m = 0.5 * np.asarray(scene.table.size_xy) - np.abs(np.asarray(scene.objects[0].p_world_init[:2]))
    assert np.all(edge_m > 0.48)
    problem = build_problem(scene, seed=0)
    fns, p_init = problem.stream_fns, problem.values["pinit0"]
    goals = [g[0] for g in itertools.islice(fns["sample-push-goal"]("obj_0", p_init, "region"), 5) if g is not None]
    assert goals, "the planar reach test refused every push goal"
    goal = goals[0]
    pushes = (next(fns["inverse-reachable-kinematics"]("obj_0", p_init, goal, align))
              for (align,) in fns["sample-align"]("obj_0", p_init, goal))
    assert any(push is not None for push in pushes)


def test_one_block_is_solved_with_concrete_trajectories(solved):
    problem, plan = solved
    assert plan.solved, plan.reason
    assert plan.skills == ["move_base", "align", "push"]
    move, align, push = plan.steps
    assert is_diff_drive_feasible(move.args["t"].path)
    assert isinstance(move.args["q2"], BaseConf)
    end, goal = move.args["t"].path[-1], move.args["q2"].xy_yaw
    np.testing.assert_allclose(end[:2], goal[:2], atol=1e-9)
    assert abs(wrap_angle(end[2] - goal[2])) < 1e-9
    push_targets = push.args["t2"].segments[0].path
    assert len(push_targets) - 1 <= MAX_PUSH_STEPS
    assert np.max(np.abs(np.diff(push_targets, axis=0))) <= MAX_DQ_RAD + 1e-9
    np.testing.assert_allclose(push_targets[0], align.args["t"].q_end)
    assert problem.context.scene.region.contains_xy(push.args["p2"].p_world[:2])


def test_executed_push_moves_the_block_to_its_goal(scene, solved):
    _, plan = solved
    result = Executor(scene).run(plan)
    assert result.skills == plan.skills
    (push,) = result.pushes
    start = np.asarray(scene.objects[0].p_world_init)
    assert np.linalg.norm(push.p_world_final[:2] - push.p_world_goal[:2]) < np.linalg.norm(start[:2] - push.p_world_goal[:2])
    assert np.all(np.isfinite(push.p_world_final))


def test_a_full_region_is_not_solved_within_budget():
    scene = build_scene(SceneConfig(n_objects=2, n_pushable=1, seed=0))
    cramped = dataclasses.replace(scene, region=RegionSpec(scene.region.center_xy, (0.09, 0.09)))  # room for one block
    plan = solve(build_problem(cramped), budget_s=3.0)
    assert not plan.solved and plan.reason.startswith("not solved within budget")
    assert plan.solve_time_s < 4.0


def test_a_floating_block_is_a_malformed_problem(scene):
    obj = scene.objects[0]
    floating = dataclasses.replace(obj, p_world_init=(obj.p_world_init[0], obj.p_world_init[1], obj.p_world_init[2] + 0.2))
    with pytest.raises(PlanningError, match="not resting on the table"):
        build_problem(dataclasses.replace(scene, objects=(floating,)))


def test_the_base_keeps_turning_past_a_full_turn(scene):
    """Plans that drive around the table add up more than a full turn of yaw; the servo follows it."""
    executor = Executor(scene)
    executor.reset()
    start = build_problem(scene).values["q0"]
    turns = np.linspace(0.0, -5.0 * np.pi, 61)  # two and a half turns clockwise, in place
    path = np.column_stack([np.full_like(turns, start.x), np.full_like(turns, start.y), turns])
    goal = BaseConf(start.x, start.y, wrap_angle(turns[-1]), start.torso)
    step = Step("move_base", {"t": BaseTraj(path, start, goal, start.torso)}, "(move_base q0 q1 t)")
    executor.step(step, ExecutionResult())
    yaw = executor.data.qpos[executor.base_qpos[2]]
    assert yaw == pytest.approx(turns[-1], abs=0.05)
