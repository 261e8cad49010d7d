"""Per-epoch losses as CSV: one row per (epoch, seed), columns `train_<metric>` and `valid_<metric>`."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


class History:
    """Appends epochs to `path`; on resume, rows after `keep_through` (not checkpointed) are dropped."""

    def __init__(self, path: Path, keep_through: int = 0):
        self.path = Path(path)
        rows = self._rows()
        self.columns = list(rows[0]) if rows else None
        kept = [r for r in rows if int(r["epoch"]) <= keep_through]
        self.path.write_text("")
        if self.columns:
            self._write(kept, header=True)

    def append(self, epoch: int, metrics: dict[str, np.ndarray]) -> None:
        """metrics: "train/<name>" and "valid/<name>" → per-seed values (S,)."""
        values = {k.replace("/", "_"): np.asarray(v) for k, v in sorted(metrics.items())}
        header = self.columns is None
        if header:
            self.columns = ["epoch", "seed", *values]
        seeds = len(next(iter(values.values())))
        self._write([{"epoch": epoch, "seed": s, **{k: float(v[s]) for k, v in values.items()}}
                     for s in range(seeds)], header)

    def last_epoch(self) -> dict[str, list[float]]:
        """Columns of the last epoch written, one value per seed."""
        rows = self._rows()
        if not rows:
            return {}
        last = [r for r in rows if r["epoch"] == rows[-1]["epoch"]]
        return {k: [float(r[k]) for r in last] for k in self.columns[2:]}

    def _rows(self) -> list[dict[str, str]]:
        if not self.path.exists():
            return []
        with self.path.open(newline="") as f:
            return list(csv.DictReader(f))

    def _write(self, rows, header: bool) -> None:
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.columns)
            if header:
                writer.writeheader()
            writer.writerows(rows)
