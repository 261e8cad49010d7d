"""One collection problem up to its final push: build the seeded scene, solve it with TAMP, and
execute the plan in MuJoCo C (scripted skills) up to the start of its last push into the region."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from models import SceneConfig, build_scene
from models.scene import Scene
from mjx_tamp.collect.push import PushStart
from planners.plan import Plan

SEED_STRIDE = 1_000_003  # problem k of collection seed s uses scene seed s * SEED_STRIDE + k


@dataclass(frozen=True)
class Prepared:
    scene: Scene
    fields: dict  # the part's fields so far: status ('unsolved', 'no_push' or 'push'), solve_time_s
    start: PushStart | None  # when status is 'push'


def scene_config(n_objects: int, seed: int, k: int) -> SceneConfig:
    return SceneConfig(n_objects=n_objects, n_pushable=1, seed=seed * SEED_STRIDE + k)


def prepare(n_objects: int, seed: int, k: int, budget_s: float, give_up_after: int | None = None) -> Prepared:
    """`give_up_after`: the solver's (planners.solver): a stream instance failing its first N calls is exhausted."""
    from planners import build_problem, solve

    scene = build_scene(scene_config(n_objects, seed, k))
    plan = solve(build_problem(scene), budget_s=budget_s, give_up_after=give_up_after)
    fields = {"status": "unsolved", "solve_time_s": plan.solve_time_s}
    if not plan.solved:
        return Prepared(scene, fields, None)
    final = final_push(scene, plan)
    if final is None:
        return Prepared(scene, fields | {"status": "no_push"}, None)
    return Prepared(scene, fields | {"status": "push"}, push_start(scene, plan, final))


def final_push(scene: Scene, plan: Plan) -> int | None:
    """Index of the plan's last push step whose goal lies inside the region (None: there is none)."""
    pushes = [i for i, step in enumerate(plan.steps)
              if step.name == "push" and scene.region.contains_xy(step.args["p2"].p_world[:2])]
    return pushes[-1] if pushes else None


def push_start(scene: Scene, plan: Plan, index: int) -> PushStart:
    """Execute the steps before `plan.steps[index]` (a push) and return the state the push starts from."""
    from planners.tiago.executor import Executor
    from planners.tiago.skills import PushRequest, scripted_actions

    executor = Executor(scene)
    executor.run(dataclasses.replace(plan, steps=plan.steps[:index]))
    step = plan.steps[index]
    traj, goal = step.args["t2"], step.args["p2"].p_world
    request = PushRequest(traj.obj, goal.copy(), traj.segments[0].path)
    return PushStart(traj.obj, executor.data.qpos.copy(), executor.data.ctrl.copy(), goal.copy(),
                     scripted_actions(request)[:request.max_steps])
