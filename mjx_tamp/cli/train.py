"""`mjx-tamp train {bc-rnn,bcq} --data FILE --seeds N --epochs E --out DIR`: train offline learners;
`mjx-tamp train tqc --instances FILE --seeds N --episodes E --out DIR`: online TQC + HER in MJX
(mjx_tamp/online/cli.py).

All seeds train in one compiled program. The run directory gets config.json, losses.csv and orbax
checkpoints; running the same command again resumes from the last checkpoint. Exit codes: 0 done,
2 bad data or arguments, 3 training stopped on a NaN/infinite loss.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from learners import (ALGORITHMS, LearnerError, NonFiniteLossError, TrainConfig, default_config, fit,
                      with_overrides)
from mjx_tamp.cli.output import add_json_flag, emit
from mjx_tamp.online import cli as online_cli

_DEFAULTS = {f.name: f.default for f in dataclasses.fields(TrainConfig)}


def register(subparsers) -> None:
    p = subparsers.add_parser("train", help="train BC-RNN or BCQ on a dataset, or TQC online (resumable)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("algo", choices=sorted([*ALGORITHMS, "tqc"]), help="learner to train")
    p.add_argument("--data", help="robomimic-format HDF5 dataset (bc-rnn, bcq)")
    p.add_argument("--out", required=True, help="run directory (resumed when it exists)")
    p.add_argument("--seeds", type=int, default=_DEFAULTS["seeds"], help="seeds trained together")
    p.add_argument("--epochs", type=int, default=_DEFAULTS["epochs"],
                   help="epochs of 100 gradient steps (default: %(default)s)")
    p.add_argument("--seed", type=int, default=_DEFAULTS["seed"], help="base seed")
    p.add_argument("--checkpoint-every", type=int,
                   help=f"epochs between checkpoints (default: {_DEFAULTS['checkpoint_every']}); "
                        f"tqc: episodes (default: {online_cli.DEFAULTS.checkpoint_every})")
    p.add_argument("--obs-keys", help="comma-separated observation keys (default: the 14-D schema)")
    p.add_argument("--goal-keys", help="comma-separated goal keys (default: goal_pos)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=JSON",
                   help="override a config field, e.g. --set algo.hidden_dim=32 (names: config.json)")
    online_cli.add_arguments(p)
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    try:
        if args.algo == "tqc":
            return online_cli.run(args, _overrides(args))
        if not args.data:
            raise LearnerError(f"{args.algo} trains on a dataset: give --data FILE")
        checkpoint_every = _DEFAULTS["checkpoint_every"] if args.checkpoint_every is None else args.checkpoint_every
        config = with_overrides(
            default_config(args.algo, str(Path(args.data).resolve()), seeds=args.seeds,
                           epochs=args.epochs, seed=args.seed, checkpoint_every=checkpoint_every),
            _overrides(args))
        result = fit(config, args.out, progress=not args.no_progress)
    except NonFiniteLossError as err:
        return _fail(err, 3)
    except LearnerError as err:
        return _fail(err, 2)
    train, valid = result.final_train_loss, result.final_valid_loss
    record = {
        "algo": args.algo,
        "out_dir": result.out_dir,
        "checkpoints": result.checkpoints,
        "epochs": result.epochs,
        "seeds": config.seeds,
        "final_train_loss": sum(train) / len(train),
        "final_valid_loss": sum(valid) / len(valid),
        "final_train_loss_per_seed": train,
        "final_valid_loss_per_seed": valid,
        "resumed_from": result.resumed_from,
    }
    human = (f"{args.algo}: {result.epochs} epochs × {config.seeds} seeds → {result.out_dir}\n"
             f"final loss (mean over seeds): train {record['final_train_loss']:.5g}, "
             f"valid {record['final_valid_loss']:.5g}; checkpoints: {len(result.checkpoints)}")
    emit(args, record, human)
    return 0


def _overrides(args) -> dict[str, str]:
    pairs = {}
    for item in args.set:
        field, sep, value = item.partition("=")
        if not sep:
            raise LearnerError(f"--set expects FIELD=VALUE, got {item!r}")
        pairs[field.strip()] = value
    for flag, field in ((args.obs_keys, "data.obs_keys"), (args.goal_keys, "data.goal_keys")):
        if flag:
            pairs[field] = json.dumps([k.strip() for k in flag.split(",")])
    return pairs


def _fail(err: Exception, code: int) -> int:
    print(f"mjx-tamp train: error: {err}", file=sys.stderr)
    return code
