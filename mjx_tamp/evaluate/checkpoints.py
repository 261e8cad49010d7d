"""Load a checkpoint of any training run (offline learners or TQC) for acting."""

from __future__ import annotations

from pathlib import Path


def load_policy_checkpoint(run_dir: str | Path, epoch: int | None = None):
    """`learners.checkpoint.Restored` of `run_dir` at `epoch` (default: the latest).

    For TQC runs the checkpoint number counts training episodes rather than epochs."""
    from learners.checkpoint import load_checkpoint
    from learners.tqc_checkpoint import is_tqc_run, load_tqc_checkpoint

    load = load_tqc_checkpoint if is_tqc_run(run_dir) else load_checkpoint
    return load(run_dir, epoch)
