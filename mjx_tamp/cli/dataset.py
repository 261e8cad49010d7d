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
            problems += _off_table(f)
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


def _off_table(f) -> list[str]:
    """Demos whose block centre goes below the table top of the file's scene (env_args); such a block
    fell off the table (collections before the off-table check kept them). Files without a scene are
    not checked."""
    import json

    import numpy as np

    scene = json.loads(f["data"].attrs.get("env_args", "{}")).get("env_kwargs", {}).get("scene", {})
    top_z = scene.get("table_top_z_m")
    if top_z is None:
        return []
    found = []
    for name, g in f["data"].items():
        z = g["obs/object_pos"][:, 2]
        below = np.flatnonzero(z < top_z)
        if below.size:
            found.append(f"{name}: from step {below[0]} the block is below the table top "
                         f"({z[below[0]]:.3f} m < {top_z} m): it fell off the table; collect again to drop it")
    return found
