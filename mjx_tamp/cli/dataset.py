"""`mjx-tamp dataset check FILE`: validate a demonstration file; non-zero exit when it is broken."""

from __future__ import annotations

from mjx_tamp.cli.output import add_json_flag, emit

BROKEN_EXIT = 1


def register(subparsers) -> None:
    p = subparsers.add_parser("dataset", help="dataset tools")
    sub = p.add_subparsers(dest="action", required=True)
    check = sub.add_parser("check", help="validate schema, lengths and values of a robomimic-format file")
    check.add_argument("file")
    add_json_flag(check)
    check.set_defaults(func=run_check)


def run_check(args) -> int:
    import h5py

    from learners import DataConfig, LearnerError, load_dataset
    from mjx_tamp.collect.demo import MAX_STEPS

    problems = []
    demos = transitions = 0
    try:
        dataset = load_dataset(DataConfig(path=args.file))
        with h5py.File(args.file, "r") as f:
            lengths = {name: int(g.attrs["num_samples"]) for name, g in f["data"].items()}
        demos, transitions = len(lengths), sum(lengths.values())
        problems += [f"{name} has {n} steps (over {MAX_STEPS})" for name, n in lengths.items() if n > MAX_STEPS]
        del dataset
    except (LearnerError, OSError, KeyError) as err:
        problems.append(str(err))
    record = {"ok": not problems, "demos": demos, "transitions": transitions, "problems": problems}
    human = (f"ok: {demos} demos, {transitions} transitions" if not problems
             else "broken: " + "; ".join(problems))
    emit(args, record, human)
    return 0 if not problems else BROKEN_EXIT
