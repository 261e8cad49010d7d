"""`mjx-tamp instances`: a fixed evaluation instance set (push starts after align, goals, scripted push)."""

from __future__ import annotations

from mjx_tamp.cli.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("instances", help="make an evaluation instance set from TAMP-solved problems")
    p.add_argument("--n", type=int, default=100, help="number of instances")
    p.add_argument("--objects", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--budget", type=float, default=30.0, help="TAMP budget per problem [s]")
    p.add_argument("--horizon", type=int, default=200, help="longest scripted push kept [control steps]")
    p.add_argument("--source", choices=("tamp", "reference"), default="tamp",
                   help="reference: planner-free push starts (for smoke tests)")
    p.add_argument("--workers", type=int, default=1, help="processes solving problems (same set for any number)")
    p.add_argument("--out", required=True, help="output .npz file")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from mjx_tamp.evaluate.instances import reference_instances
    from mjx_tamp.evaluate.tamp_instances import tamp_instances

    if args.source == "tamp":
        instances = tamp_instances(args.n, args.objects, args.seed, args.budget, args.horizon,
                                   progress=not args.json, workers=args.workers)
    else:
        instances = reference_instances(args.n, args.seed, args.horizon)
    path = instances.save(args.out)
    record = {"instances": len(instances), "path": str(path), "source": instances.source,
              "mean_scripted_steps": float(instances.scripted_steps.mean())}
    emit(args, record, f"wrote {len(instances)} instances to {path} ({instances.source})")
    return 0
