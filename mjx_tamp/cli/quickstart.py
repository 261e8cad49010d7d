"""`mjx-tamp quickstart [--out DIR]`: the whole pipeline at a small default scale, CPU-friendly."""

from __future__ import annotations

from mjx_tamp.cli.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("quickstart", help="the whole pipeline in minutes on a CPU: scene, TAMP, demos, "
                                                 "BC-RNN and BCQ, evaluation, plot and table")
    p.add_argument("--out", default="quickstart", help="output folder (re-running resumes it)")
    p.add_argument("--no-progress", action="store_true", help="hide progress bars")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from experiments.quickstart import quickstart

    quiet = args.json or args.no_progress
    outcome = quickstart(args.out, progress=not quiet, log=(lambda *_: None) if args.json else print)
    emit(args, outcome, f"done in {outcome['seconds'] / 60:.1f} min: {outcome['report']}")
    return 0
