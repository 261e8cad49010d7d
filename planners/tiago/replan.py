"""Closed-loop execution: the plan is solved again from the observed state when a push leaves its
block off plan.

The paper executes TAMP plans open loop (`Executor.run`), so a push that leaves its block away from
the pose the plan pushed it to spoils every later step that relies on that pose (the next `align`
misses the block). Here, after every push, the block's observed pose is compared with the planned
one. When it is off plan (not Executor.rests_as_planned: more than 1 cm away, turned more than
0.15 rad, or tipped) and some block is still outside the region, the rest of the plan is dropped and
the problem is solved again from the observed state: the base where it stands, every block where it
rests and on the face it rests on (a tipped block lies on a side), the same goal (blocks already in
the region satisfy it). At most `max_replans` times. When the state cannot be planned from (a block
leaning on something, or off the table) or no plan is found within the budget, the rest of the
current plan runs open loop, as without replanning, and the result says why.
"""

from __future__ import annotations

from mjx_tamp.errors import PlanningError
from planners.plan import Plan, Step
from planners.solver import solve
from planners.tiago.executor import ExecutionResult, Executor
from planners.tiago.problem import build_problem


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
        if (step.name != "push" or result.replans == max_replans or executor.rests_as_planned(step.args["p2"])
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

