"""Closed-loop execution: the plan is solved again from the observed state when a push leaves its
block off plan.

The paper executes TAMP plans open loop (`Executor.run`), so a push that leaves its block away from
the pose the plan pushed it to spoils every later step that relies on that pose (the next `align`
misses the block). Here, after every push, the block's observed pose is compared with the planned
one. When it is more than REPLAN_TOL_M away, turned more than REPLAN_TOL_RAD (modulo the turns that
map its footprint onto itself: a quarter turn standing up, a half turn on a side) or tipped, and some
block is still outside the region, the rest of the plan is dropped and the problem is solved again
from the observed state: the base where it stands, every block where it rests and on the face it
rests on (a tipped block lies on a side), the same goal (blocks already in the region satisfy it). At
most `max_replans` times. When the state cannot be planned from (a block leaning on something or off
the table) or no plan is found within the budget, the rest of the current plan runs open loop, as
without replanning, and the result says why.
"""

from __future__ import annotations

import numpy as np

from mjx_tamp.errors import PlanningError
from planners.geometry.frames import wrap_angle
from planners.geometry.samplers import resting_size
from planners.plan import Plan, Step
from planners.solver import solve
from planners.tiago.executor import ExecutionResult, Executor
from planners.tiago.problem import build_problem
from planners.tiago.values import ObjPose

REPLAN_TOL_M = 0.01
REPLAN_TOL_RAD = 0.15


def execute_with_replanning(executor: Executor, plan: Plan, budget_s: float, max_replans: int,
                            seed: int = 0) -> ExecutionResult:
    """Reset to the scene's initial state and execute `plan`, solving again (with `budget_s` each,
    streams seeded by (`seed`, attempt)) after a push that leaves its block off plan."""
    if max_replans < 0:
        raise PlanningError(f"max_replans is {max_replans}: give 0 (open loop) or more")
    executor.reset()
    result = ExecutionResult()
    steps = list(plan.steps)
    while steps:
        step = steps.pop(0)
        executor.step(step, result)
        if (step.name != "push" or result.replans == max_replans or not _off_plan(executor, step)
                or all(executor.blocks_in_region().values())):
            continue
        result.replans += 1
        try:
            problem = build_problem(executor.scene, seed=(seed, result.replans), state=executor.observed_state())
        except PlanningError as error:
            result.replan_error = str(error)
            continue
        again = solve(problem, budget_s=budget_s)
        if again.solved:
            steps = list(again.steps)
        else:
            result.replan_error = f"no plan from the observed state: {again.reason}"
    executor.finish(result)
    return result


def _off_plan(executor: Executor, push: Step) -> bool:
    """The block of `push` is farther from the pose the plan pushed it to than the tolerances, or not
    resting on the face the plan has it on."""
    planned: ObjPose = push.args["p2"]
    try:
        pose = executor.resting_pose(planned.obj)
    except PlanningError:  # leaning, or off the table
        return True
    if not np.array_equal(pose.rest, planned.rest):
        return True
    footprint = resting_size(executor.specs[planned.obj].size_m, pose.rest)[:2]
    symmetric_turns = 4.0 if np.isclose(footprint[0], footprint[1]) else 2.0  # per full turn
    turn = abs(wrap_angle(symmetric_turns * (pose.yaw - planned.yaw))) / symmetric_turns
    return float(np.linalg.norm(pose.p_world[:2] - planned.p_world[:2])) > REPLAN_TOL_M or turn > REPLAN_TOL_RAD
