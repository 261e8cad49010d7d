"""`mjx-tamp collect`: push demonstrations from TAMP into a robomimic-format HDF5 (resumable)."""

from __future__ import annotations

from mjx_tamp.cli.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("collect", help="collect push demonstrations with the TAMP solver (resumable)")
    p.add_argument("--demos", type=int, required=True)
    p.add_argument("--objects", type=int, default=1)
    p.add_argument("--out", required=True, help="folder: parts/ while collecting, demos.hdf5 at the end")
    p.add_argument("--workers", type=int, default=1, help="processes solving TAMP problems (one core each)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--budget", type=float, default=30.0, help="TAMP budget per problem [s]")
    p.add_argument("--backend", choices=("mujoco", "mjx"), default="mujoco",
                   help="where the recorded pushes run: MuJoCo C in the workers, or batched on MJX (GPU)")
    p.add_argument("--mjx-batch", type=int, default=256, help="pushes per MJX program call (padded; compiled once)")
    p.add_argument("--give-up-after", type=int, default=50,
                   help="the solver gives up a stream instance whose first N calls failed (0: never, the paper's solver)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from mjx_tamp.collect.collector import CollectConfig, collect

    config = CollectConfig(args.demos, args.objects, args.seed, args.budget, args.workers, args.backend, args.mjx_batch,
                           args.give_up_after or None)
    record = collect(args.out, config, progress=not args.json)
    emit(args, record, f"{record['demos']} demos, {record['transitions']} transitions -> {record['path']} "
                       f"({record['demos_per_s']:.2f} demos/s on {record['backend']}; TAMP solve rate "
                       f"{record['solve_rate']:.2f}; scripted push success {record['scripted_success_rate']:.2f})")
    return 0
