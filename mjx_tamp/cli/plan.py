"""`mjx-tamp plan`: solve one TAMP problem; exit 0 when solved, 3 when not solved within the budget."""

from __future__ import annotations

from models import SceneConfig, build_scene
from mjx_tamp.cli.output import add_json_flag, emit
from planners import DEFAULT_BUDGET_S, build_problem, solve

NOT_SOLVED_EXIT = 3


def register(subparsers) -> None:
    p = subparsers.add_parser("plan", help="solve one TAMP problem (task planning with streams) and print the skills")
    p.add_argument("--objects", type=int, default=1, help="number of blocks (1-5)")
    p.add_argument("--pushable", type=int, default=1, help="how many of them are not graspable (must be pushed)")
    p.add_argument("--seed", type=int, default=0, help="scene and stream sampling seed")
    p.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S, metavar="SECONDS", help="wall-clock budget")
    p.add_argument("--execute", action="store_true", help="run the plan in MuJoCo and report the pushes")
    p.add_argument("--push", default="scripted", metavar="scripted|RUN_DIR",
                   help="push skill for --execute: the scripted push or a trained run (closed loop)")
    p.add_argument("--push-epoch", type=int, help="checkpoint of --push RUN_DIR (default: the latest)")
    p.add_argument("--push-seed-index", type=int, default=0, help="which seed of --push RUN_DIR acts")
    p.add_argument("--replans", type=int, default=0, metavar="N",
                   help="for --execute: after a push that leaves its block off plan, solve again from the observed "
                        "state, at most N times (default 0: open loop, as in the paper)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    scene = build_scene(SceneConfig(n_objects=args.objects, n_pushable=args.pushable, seed=args.seed))
    plan = solve(build_problem(scene), budget_s=args.budget)
    record = {
        "solved": plan.solved,
        "solve_time_s": plan.solve_time_s,
        "skills": plan.skills,
        "steps": [s.pddl for s in plan.steps],
        "stats": plan.stats.as_dict(),
    }
    if not plan.solved:
        record["reason"] = plan.reason
    lines = [f"{'solved' if plan.solved else 'not solved'} in {plan.solve_time_s:.2f} s"
             + ("" if plan.solved else f": {plan.reason}")]
    lines += [f"  {k + 1}. {s.pddl}" for k, s in enumerate(plan.steps)]
    stats = plan.stats
    lines.append(f"task planner: {stats.task_plans} calls ({stats.task_plans_cached} cached), {stats.task_plan_time_s:.2f} s")
    lines += [f"  stream {name}: {calls} calls, {stats.stream_failures.get(name, 0)} failed, {stats.stream_time_s[name]:.2f} s"
              for name, calls in sorted(stats.stream_calls.items())]
    if args.execute and plan.solved:
        from mjx_tamp.skills import SkillLibrary
        from planners.tiago.executor import Executor
        from planners.tiago.replan import execute_with_replanning

        library = SkillLibrary(push=args.push, epoch=args.push_epoch, seed_index=args.push_seed_index)
        executor = Executor(scene, push_skill=library.push_factory())
        result = execute_with_replanning(executor, plan, args.budget, args.replans, args.seed)
        record["execution"] = {
            "task_success": result.task_success,
            "push_skill": args.push,
            "pushes": [{"obj": p.obj, "error_m": p.error_m, "in_region": p.in_region, "success": p.success} for p in result.pushes],
            "replans": result.replans,
            "replan_error": result.replan_error,
        }
        lines.append(f"executed: task {'succeeded' if result.task_success else 'failed'}; pushes: "
                     + ", ".join(f"{p.obj} {p.error_m * 100:.1f} cm from goal" for p in result.pushes)
                     + (f"; solved again {result.replans} times" if args.replans else "")
                     + (f" ({result.replan_error})" if result.replan_error else ""))
    emit(args, record, "\n".join(lines))
    return 0 if plan.solved else NOT_SOLVED_EXIT
