"""`mjx-tamp collect`: push demonstrations from TAMP into a robomimic-format HDF5 (resumable)."""

from __future__ import annotations

from mjx_tamp.cli.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("collect", help="collect push demonstrations with the TAMP solver (resumable)")
    p.add_argument("--demos", type=int, required=True)
    p.add_argument("--objects", type=int, default=1)
    p.add_argument("--out", required=True, help="folder: parts/ while collecting, demos.hdf5 at the end")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--budget", type=float, default=30.0, help="TAMP budget per problem [s]")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from mjx_tamp.collect.collector import CollectConfig, collect

    config = CollectConfig(args.demos, args.objects, args.seed, args.budget, args.workers)
    record = collect(args.out, config, progress=not args.json)
    emit(args, record, f"{record['demos']} demos, {record['transitions']} transitions -> {record['path']} "
                       f"({record['demos_per_s']:.2f} demos/s; TAMP solve rate {record['solve_rate']:.2f}; "
                       f"scripted push success {record['scripted_success_rate']:.2f})")
    return 0
