"""Closed-loop execution: the plan is solved again from the observed state when a push leaves its
block off plan.

The paper executes TAMP plans open loop (`Executor.run`), so a push that leaves its block away from
the pose the plan pushed it to spoils every later step that relies on that pose (the next `align`
misses the block). Here, after every push, the block's observed pose is compared with the planned
one. When it is more than REPLAN_TOL_M away, or turned more than REPLAN_TOL_RAD (modulo a quarter
turn: the blocks are square), and some block is still outside the region, the rest of the plan is
dropped and the problem is solved again from the observed state: the base where it stands, every
block where it rests, the same goal (blocks already in the region satisfy it). At most
`max_replans` times. When the state cannot be planned from (a block tipped over or off the table)
or no plan is found within the budget, the rest of the current plan runs open loop, as without
replanning, and the result says why.
"""

from __future__ import annotations

import numpy as np

from mjx_tamp.errors import PlanningError
from planners.geometry.frames import wrap_angle, yaw_of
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
    """The block of `push` is farther from the pose the plan pushed it to than the tolerances."""
    planned: ObjPose = push.args["p2"]
    p_world, R = executor.block_frame(planned.obj)
    turn = abs(wrap_angle(4.0 * (yaw_of(R) - planned.yaw))) / 4.0  # modulo a quarter turn
    return float(np.linalg.norm(p_world[:2] - planned.p_world[:2])) > REPLAN_TOL_M or turn > REPLAN_TOL_RAD
