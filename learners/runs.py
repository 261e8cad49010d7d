"""Guards of a resumable run directory, shared by the offline and the online training loops."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from learners.checkpoint import Checkpoints
from learners.errors import NonFiniteLossError


def check_same_run(out: Path, old: dict | None, new: dict, error: type[Exception]) -> None:
    """Raise `error` when the run recorded in `out` (`old`, config JSON; None: no run yet) differs from `new`."""
    if old is None or old == new:
        return
    raise error(f"{out} holds a run with a different configuration ({', '.join(sorted(changed_fields(old, new)))}); "
                "use a new --out, or the same settings to resume")


def changed_fields(a: dict, b: dict, prefix: str = "") -> list[str]:
    """Dotted names of the fields whose values differ between two nested records."""
    out = []
    for k in set(a) | set(b):
        if isinstance(a.get(k), dict) and isinstance(b.get(k), dict):
            out += changed_fields(a[k], b[k], f"{prefix}{k}.")
        elif a.get(k) != b.get(k):
            out.append(f"{prefix}{k}")
    return out


def last_saved(ckpts: Checkpoints, limit: int, unit: str, flag: str, error: type[Exception]) -> int:
    """The newest saved step (0 when none); `error` when it is beyond the requested `limit`."""
    saved = ckpts.epochs()
    if saved and saved[-1] > limit:
        raise error(f"{ckpts.directory} already holds {saved[-1]} {unit} > {flag} {limit}; "
                    f"ask for at least {saved[-1]} or use a new --out")
    return saved[-1] if saved else 0


def raise_if_non_finite(bad: np.ndarray, when: str, step: int, ckpts: Checkpoints, advice: str) -> None:
    """NonFiniteLossError naming the seeds flagged in `bad` (per seed) and the last good checkpoint."""
    if not np.any(bad):
        return
    seeds = [int(s) for s in np.flatnonzero(bad)]
    saved = ckpts.epochs()
    last = ckpts.path(saved[-1]) if saved else None
    kept = f"the last good checkpoint is {last}" if last else "no checkpoint was saved yet"
    raise NonFiniteLossError(f"training became NaN or infinite {when} for seeds {seeds}; training stopped and "
                             f"{kept}. {advice}", step, seeds, last)
