"""Whole-task runs: TAMP plans executed end to end with each push skill of the library.

Problem j of a k-object set uses scene seed `seed * SEED_STRIDE + j` (one block not graspable). Each
problem is solved once and its plan executed with every skill (the scripted push, and each seed of the
learned policies), open loop as in the paper and, with `max_replans` > 0, once more solving again
after every push that leaves its block off plan (planners.tiago.replan). A record per problem is
appended to a JSON-lines file as soon as it is done, so an interrupted run resumes after the problems
it finished. Workers run JAX on the CPU (the policies are small; the GPU stays free for other stages).
"""

from __future__ import annotations

import json
import os
from multiprocessing import get_context
from pathlib import Path

from mjx_tamp.evaluate.tamp_instances import SEED_STRIDE

_LIBRARIES: dict = {}


def run_problems(path: Path, n_objects: int, problems: int, seed: int, budget_s: float,
                 skills: dict[str, dict], workers: int, max_replans: int = 0) -> list[dict]:
    """Records of problems 0..problems-1 (from `path`, running the missing ones, and again the solved
    ones that lack one of `skills` or were run with another `max_replans`; the later record of a
    problem wins).

    skills: name → SkillLibrary fields (mjx_tamp.skills). A record holds `solved`, `max_replans`, and
    per skill `task_success` (every block in the region) and `push_success` (the last push into the
    region) and `pushes_tipped` (pushes that left their block tipped, PushOutcome.tipped), open loop,
    and with `max_replans` > 0 the same with replanning under `replanning`, with the number of
    `replans` and `replan_error` (why the latest failed replan failed, "" if none did)."""
    done = _read(path)
    todo = [j for j in range(problems)
            if j not in done or done[j]["solved"] and (not set(skills) <= set(done[j]["skills"])
                                                       or done[j].get("max_replans", 0) != max_replans)]
    if todo:
        ctx = get_context("spawn")
        with ctx.Pool(max(1, min(workers, len(todo))), initializer=_init_worker, initargs=(skills,)) as pool, \
                open(path, "a") as f:
            args = [(n_objects, seed * SEED_STRIDE + j, j, budget_s, max_replans) for j in todo]
            for record in pool.imap_unordered(_solve_and_execute, args):
                f.write(json.dumps(record) + "\n")
                f.flush()
                done[record["problem"]] = record
    return [done[j] for j in range(problems)]


def _read(path: Path) -> dict[int, dict]:
    if not path.exists():
        return {}
    records = {}
    for line in path.read_text().splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:  # a line cut by a kill: that problem runs again
            continue
        records[record["problem"]] = record
    return records


def _init_worker(skills: dict[str, dict]) -> None:
    os.environ["JAX_PLATFORMS"] = "cpu"
    from mjx_tamp.skills import SkillLibrary

    _LIBRARIES.update({name: SkillLibrary(**fields).push_factory() for name, fields in skills.items()})


def _solve_and_execute(args) -> dict:
    n_objects, scene_seed, problem, budget_s, max_replans = args
    from models import SceneConfig, build_scene
    from planners import build_problem, solve
    from planners.tiago.executor import Executor
    from planners.tiago.replan import execute_with_replanning

    scene = build_scene(SceneConfig(n_objects=n_objects, n_pushable=1, seed=scene_seed))
    plan = solve(build_problem(scene), budget_s=budget_s)
    record = {"problem": problem, "scene_seed": scene_seed, "solved": plan.solved, "max_replans": max_replans,
              "skills": {}}
    if plan.solved:
        for name, factory in _LIBRARIES.items():
            record["skills"][name] = _outcome(Executor(scene, push_skill=factory).run(plan))
            if max_replans:
                replanned = execute_with_replanning(Executor(scene, push_skill=factory), plan, budget_s, max_replans, scene_seed)
                record["skills"][name]["replanning"] = _outcome(replanned) | {"replans": replanned.replans,
                                                                               "replan_error": replanned.replan_error}
    return record


def _outcome(result) -> dict:
    final = [p for p in result.pushes if p.goal_in_region]
    return {"task_success": result.task_success, "push_success": bool(final and final[-1].success),
            "pushes_tipped": sum(p.tipped for p in result.pushes)}
