"""`mjx-tamp evaluate`: success matrix of a training run (or the scripted push) on an instance set."""

from __future__ import annotations

from pathlib import Path

from mjx_tamp.cli.output import add_json_flag, emit
from mjx_tamp.errors import MjxTampError


def register(subparsers) -> None:
    p = subparsers.add_parser("evaluate", help="roll out policies on fixed push instances (MJX or MuJoCo C)")
    p.add_argument("run_dir", nargs="?", help="the --out folder of `mjx-tamp train` (omit with --scripted)")
    p.add_argument("--instances", required=True, help="instance file (.npz) from `mjx-tamp instances`")
    p.add_argument("--scripted", action="store_true", help="evaluate the scripted push stored with the instances")
    p.add_argument("--backend", choices=("mjx", "mujoco"), default="mjx")
    p.add_argument("--epochs", type=int, nargs="*", help="checkpoint epochs (default: all)")
    p.add_argument("--horizon", type=int, default=200, help="control steps per episode (20 Hz)")
    p.add_argument("--seed", type=int, default=0, help="seeds the policies' sampling (BCQ)")
    p.add_argument("--out", help="folder for <policy>_episodes.csv, <policy>_summary.json and, for a run, "
                                 "<policy>_success.png (default: RUN_DIR/eval)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from mjx_tamp.evaluate.instances import load_instances
    from mjx_tamp.evaluate.run import evaluate_run, evaluate_scripted

    if bool(args.run_dir) == bool(args.scripted):
        raise MjxTampError("give either a run folder or --scripted (not both, not neither)")
    instances = load_instances(args.instances)
    if args.scripted:
        evaluation = evaluate_scripted(instances, args.backend, args.horizon, args.seed)
        out = Path(args.out or Path(args.instances).with_suffix("").as_posix() + "_eval")
    else:
        evaluation = evaluate_run(args.run_dir, instances, args.backend, args.epochs, args.horizon, args.seed)
        out = Path(args.out or Path(args.run_dir) / "eval")
    csv_path, json_path = evaluation.write(out)
    record = evaluation.summary() | {"csv": str(csv_path), "json": str(json_path), "backend": args.backend}
    written = f"{csv_path} and {json_path}"
    if not args.scripted:
        record["png"] = str(evaluation.plot(out))
        written = f"{csv_path}, {json_path} and {record['png']}"
    per_ckpt = ", ".join(f"{e}: {r:.2f}" for e, r in zip(evaluation.epochs, record["success_rate_per_checkpoint"]))
    emit(args, record, f"{evaluation.policy}: success {record['success_rate']:.3f} over {record['episodes']} episodes "
                       f"(per checkpoint {per_ckpt}); physics failures {record['physics_failures']}\n"
                       f"wrote {written}")
    return 0
