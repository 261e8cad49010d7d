"""Benchmark the TAMP solver: solve rate, solve time and the share of it spent in Fast Downward for
1-5 blocks (one of them must be pushed), and the scripted push's success over solved 1-block
problems executed in MuJoCo.

Each problem is `SceneConfig(n_objects=n, n_pushable=1, seed=s)` for s = 0, 1, ... (seeds whose scene
the builder rejects, e.g. 5 goal placements that do not fit the region, are skipped); the solver runs
single-threaded with the paper's 30 s budget. A push succeeds when the block ends within 5 cm of the
requested goal (and inside the region when the goal is there); the task succeeds when every block
ends inside the region. `--workers K` solves K problems at a time (one core each).

    PYTHONPATH=$PWD python experiments/bench_tamp.py --out results_tamp.json
    PYTHONPATH=$PWD python experiments/bench_tamp.py --objects 1 --problems 5 --budget 5   # smoke
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from tqdm import tqdm

from models import SceneConfig, build_scene
from mjx_tamp.errors import SceneError
from planners import DEFAULT_BUDGET_S, build_problem, solve
from planners.tiago.executor import Executor


def run_problem(n_objects: int, seed: int, budget_s: float, execute: bool) -> dict | None:
    """One problem's record; None when the scene builder cannot make that seed's scene."""
    try:
        scene = build_scene(SceneConfig(n_objects=n_objects, n_pushable=1, seed=seed))
    except SceneError:
        return None
    plan = solve(build_problem(scene), budget_s=budget_s)
    record = {
        "objects": n_objects, "seed": seed, "solved": plan.solved, "solve_time_s": plan.solve_time_s,
        "skills": plan.skills, "reason": plan.reason, "task_plans": plan.stats.task_plans,
        "task_plan_time_s": plan.stats.task_plan_time_s,
    }
    if execute and plan.solved:
        result = Executor(scene).run(plan)
        record["task_success"] = result.task_success
        record["pushes"] = [
            {"error_m": p.error_m, "goal_in_region": p.goal_in_region, "in_region": p.in_region, "success": p.success}
            for p in result.pushes
        ]
    return record


def summarize(records: list[dict], budget_s: float) -> dict:
    solved = [r for r in records if r["solved"]]
    times_all = [r["solve_time_s"] if r["solved"] else budget_s for r in records]
    summary = {
        "problems": len(records),
        "solved": len(solved),
        "solve_rate": len(solved) / len(records),
        "median_solve_time_s": statistics.median(times_all),  # unsolved count as the budget
        "median_solve_time_solved_s": statistics.median(r["solve_time_s"] for r in solved) if solved else None,
        "max_overrun_s": max(r["solve_time_s"] - budget_s for r in records),
        "median_skills": statistics.median(len(r["skills"]) for r in solved) if solved else None,
        "min_skills": min(len(r["skills"]) for r in solved) if solved else None,
        # the share of solve time spent in task planning (writing the SAS task and the search, wall clock)
        "task_plan_time_share": sum(r["task_plan_time_s"] for r in records) / sum(r["solve_time_s"] for r in records),
    }
    executed = [r for r in solved if "pushes" in r]
    if executed:
        final = [p for r in executed for p in r["pushes"] if p["goal_in_region"]]
        every = [p for r in executed for p in r["pushes"]]
        summary |= {
            "executed": len(executed),
            "push_success_rate": sum(p["success"] for p in every) / len(every),
            "final_push_success_rate": sum(p["success"] for p in final) / max(len(final), 1),
            "task_success_rate": sum(r["task_success"] for r in executed) / len(executed),
            "median_push_error_m": statistics.median(p["error_m"] for p in final) if final else None,
        }
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--problems", type=int, default=100, help="problems per block count (1 block)")
    parser.add_argument("--problems-multi", type=int, default=20, help="problems per block count (2-5 blocks)")
    parser.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S)
    parser.add_argument("--execute", type=int, default=100, help="execute this many solved 1-block plans (more seeds if needed)")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("results_tamp.json"))
    args = parser.parse_args()

    results = {"config": vars(args) | {"out": str(args.out)}, "date": time.strftime("%Y-%m-%d"), "by_objects": {}}
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for n in args.objects:
            count = args.problems if n == 1 else args.problems_multi
            execute = n == 1 and args.execute > 0
            futures = [pool.submit(run_problem, n, seed, args.budget, execute) for seed in range(count)]
            records = [r for f in tqdm(futures, desc=f"{n} block(s)", unit="problem") if (r := f.result()) is not None]
            entry = {"summary": summarize(records, args.budget), "records": records}
            if execute:  # the push statistics want `execute` solved problems: extra seeds if needed
                executed, seed = [r for r in records if "pushes" in r], count
                while len(executed) < args.execute and seed < count + 10 * args.execute:
                    batch = [pool.submit(run_problem, n, s, args.budget, True) for s in range(seed, seed + args.workers)]
                    executed += [r for f in batch if (r := f.result()) is not None and "pushes" in r]
                    seed += args.workers
                entry["push_summary"] = summarize(executed[:args.execute], args.budget)
            results["by_objects"][n] = entry
            print(json.dumps({"objects": n} | entry["summary"] | {"push": entry.get("push_summary")}))
            args.out.write_text(json.dumps(results, indent=1))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
