"""`mjx-tamp experiment {exp1,exp2,exp3,all} --scale {smoke,paper} --out DIR`: the paper's experiments.

Stages (collection, instances, training, evaluation, whole-task runs) resume from what DIR holds, so
an interrupted sweep continues where it stopped. Writes per-experiment CSV/PNG/JSON and DIR/REPORT.md.

`--runs` splits a sweep over calls or machines: each call trains only the named configurations, and
every other one enters the results as far as DIR holds it (its finished run, or its evaluations in
DIR/eval/, which may come from another machine without the checkpoints); `--runs none` only assembles.

`--follow` overlaps evaluation with training on one machine: while one call trains (`--runs ORL1k` or
`--runs TQC`), another (`--follow ORL1k` or `--follow TQC`) evaluates each new group of checkpoints on
the 1-object instances, then assembles; the training call finds them evaluated. Stopped, either call resumes.
"""

from __future__ import annotations

import argparse

from mjx_tamp.cli.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("experiment", help="run Experiments 1-3 (sweeps, plots, tables, report); resumable",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("experiments", nargs="+", choices=("exp1", "exp2", "exp3", "all"))
    p.add_argument("--scale", choices=("smoke", "paper"), default="smoke",
                   help="smoke: end to end on a CPU in minutes; paper: the paper's sizes (GPU machine)")
    p.add_argument("--out", required=True, help="experiment folder (one scale per folder)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=JSON",
                   help="override a field of the scale, e.g. --set epochs=500 --set 'demo_sizes=[100, 1000]' "
                        "(names: experiments/scales.py; recorded in DIR/scale.json)")
    p.add_argument("--runs", metavar="NAMES",
                   help="the configurations this call may train, comma-separated (IL100, ORL1k, ..., TQC), or none; "
                        "default: all")
    p.add_argument("--follow", metavar="NAMES",
                   help="evaluate these configurations' checkpoints (IL1k, ORL1k, ..., TQC) as other calls train "
                        "them in DIR, then assemble; trains nothing")
    p.add_argument("--follow-group", type=int, default=8, metavar="G",
                   help="checkpoints per evaluation call while following (default 8)")
    p.add_argument("--no-progress", action="store_true", help="hide progress bars")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from experiments.run import parse_runs, parse_sets, run_experiments

    outcome = run_experiments(args.experiments, args.scale, args.out, progress=not (args.no_progress or args.json),
                              overrides=parse_sets(args.set), runs=None if args.runs is None else parse_runs(args.runs),
                              follow=None if args.follow is None else parse_runs(args.follow),
                              follow_group=args.follow_group)
    emit(args, outcome, f"experiments {', '.join(outcome['results'])} at scale {args.scale} → {outcome['out']}\n"
                        f"report: {outcome['report']}")
    return 0
