"""Whole-task runs: TAMP plans executed end to end with each push skill of the library.

Problem j of a k-object set uses scene seed `seed * SEED_STRIDE + j` (one block not graspable). Each
problem is solved once and its plan executed with every skill (the scripted push, and each seed of the
learned policies), open loop as in the paper and, with `max_replans` > 0, once more solving again
after every push that leaves its block off plan (planners.tiago.replan). A record per problem is
appended to a JSON-lines file as soon as it is done, so an interrupted run resumes after the problems
it finished. Workers run JAX on the CPU (the policies are small; the GPU stays free for other stages).

The rates of finished files, per skill and as the median over each policy's seeds:
    python -m experiments.whole_task FILE.jsonl ...
"""

from __future__ import annotations

import argparse
import json
import os
import re
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from experiments.stats import median_ci
from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.tamp_instances import SEED_STRIDE

RATES = ("task_success", "push_success", "task_success_replanning", "push_success_replanning")
_SEED = re.compile(r"^(?P<policy>.+?)[/_]seed\d+$")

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


def task_rates(records: list[dict], policies: list[str]) -> dict[str, dict]:
    """Per policy, over solved problems (and, for a learned policy, over its seeds, the skills named
    "POLICY/seedI"): open loop and with replanning (NaN where the records hold no replanning runs), the
    mean number of replans, and the fraction of replanning runs in which a replan failed (a block tipped
    or off the table, or no plan within the budget; NaN for records written before they kept the
    reason)."""
    out = {}
    for policy in policies:
        runs = [r["skills"][name] for r in records if r["solved"]
                for name in r["skills"] if name == policy or name.startswith(policy + "/")]
        replanned = [x["replanning"] for x in runs if "replanning" in x]
        failed = [bool(x["replan_error"]) for x in replanned if "replan_error" in x]
        out[policy] = {"executions": len(runs), "replans": _mean(replanned, "replans"),
                       "replan_failed": float(np.mean(failed)) if failed else float("nan")}
        for key in ("task_success", "push_success"):
            out[policy][key] = _mean(runs, key)
            out[policy][f"{key}_replanning"] = _mean(replanned, key)
    return out


def _mean(runs: list[dict], key: str) -> float:
    return float(np.mean([x[key] for x in runs])) if runs else float("nan")


def summarize(path: Path, resamples: int = 2000) -> dict:
    """The records of one run_problems file: how many problems and how many solved, `task_rates` of
    every skill alone, and for each policy run with several seeds (skills "NAME/seedI" or "NAME_seedI")
    the median [90 % bootstrap CI] over its seeds of each of RATES."""
    records = list(_read(path).values())
    if not records:
        raise MjxTampError(f"{path} holds no whole-task records: give a JSON-lines file that "
                           "experiments.whole_task.run_problems wrote")
    names = sorted({name for r in records for name in r["skills"]})
    skills = {name: task_rates(records, [name])[name] for name in names}
    seeds: dict[str, list[str]] = {}
    for name in names:
        if match := _SEED.match(name):
            seeds.setdefault(match["policy"], []).append(name)
    over_seeds = {policy: {key: median_ci(np.array([skills[n][key] for n in group]), resamples) for key in RATES}
                  for policy, group in seeds.items() if len(group) > 1}
    return {"problems": len(records), "solved": sum(r["solved"] for r in records), "skills": skills,
            "median_over_seeds": over_seeds}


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


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="Whole-task rates of run_problems files, as JSON.")
    parser.add_argument("files", nargs="+", type=Path, help="JSON-lines files of run_problems")
    parser.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples of the CI over seeds")
    args = parser.parse_args(argv)
    print(json.dumps({str(path): summarize(path, args.resamples) for path in args.files}, indent=1))


if __name__ == "__main__":
    main()
