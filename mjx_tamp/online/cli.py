"""The `tqc` part of `mjx-tamp train`: online TQC + HER from an instance file (mjx_tamp/cli/train.py).

`mjx-tamp train tqc --instances FILE --seeds N --episodes E --out DIR [--set FIELD=JSON]` trains all
seeds in one program and resumes from the run directory's last checkpoint. Exit codes: 0 done,
2 bad instances or arguments, 3 training stopped on a NaN/infinite value.
"""

from __future__ import annotations

import sys
from pathlib import Path

from learners.errors import LearnerError, NonFiniteLossError
from mjx_tamp.cli.output import emit
from mjx_tamp.errors import MjxTampError
from mjx_tamp.online.config import OnlineConfig, with_overrides

DEFAULTS = OnlineConfig(instances="")


def add_arguments(parser) -> None:
    parser.add_argument("--instances", help="tqc: instance file of push starts and goals (`mjx-tamp instances`)")
    parser.add_argument("--episodes", type=int, default=DEFAULTS.episodes,
                        help="tqc: episodes per seed (default: %(default)s, 100 steps each)")


def run(args, overrides: dict[str, str]) -> int:
    """Train TQC for `args`; `overrides` are the `--set` fields of OnlineConfig (names: config.json)."""
    from mjx_tamp.online.train import train_online  # imports MJX

    if not args.instances:
        return _fail(MjxTampError("tqc trains from push instances: give --instances FILE"), 2)
    try:
        fields = {"seeds": str(args.seeds), "seed": str(args.seed), "episodes": str(args.episodes),
                  "checkpoint_every": str(DEFAULTS.checkpoint_every if args.checkpoint_every is None
                                                  else args.checkpoint_every)}
        config = with_overrides(OnlineConfig(instances=str(Path(args.instances).resolve())),
                                {**fields, **overrides})
        result = train_online(config, args.out, progress=not args.no_progress)
    except NonFiniteLossError as err:
        return _fail(err, 3)
    except (LearnerError, MjxTampError) as err:
        return _fail(err, 2)
    final = {k: sum(v) / len(v) for k, v in result.final.items()}
    totals = {k: sum(v) for k, v in result.totals.items()}
    record = {
        "algo": "tqc",
        "out_dir": result.out_dir,
        "checkpoints": result.checkpoints,
        "episodes": result.episodes,
        "epochs": config.rounds,  # rounds: one episode in every environment
        "seeds": config.seeds,
        "interactions_per_seed": result.episodes * config.horizon,
        "update_to_data": config.update_to_data,
        "final_train_loss": final.get("critic_loss"),
        "final_valid_loss": None,
        "final_success_rate": final["success_rate"],
        "final": final,
        "collisions": totals,
        "collisions_per_seed": result.totals,
        "resumed_from": result.resumed_from,
    }
    contacts = ", ".join(f"{k} {int(v)}" for k, v in totals.items() if k.endswith("_episodes"))
    human = (f"tqc: {result.episodes} episodes × {config.seeds} seeds → {result.out_dir}\n"
             f"last round success rate {final['success_rate']:.3f}; episodes with contacts: {contacts}; "
             f"checkpoints: {len(result.checkpoints)}")
    emit(args, record, human)
    return 0


def _fail(err: Exception, code: int) -> int:
    print(f"mjx-tamp train: error: {err}", file=sys.stderr)
    return code
