"""Part files: one small `.npz` per finished problem, `parts/<k>.npz`, written atomically (a temporary
file, then a rename), so a collector killed at any moment leaves only whole parts behind."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

FOLDER = "parts"


def write_part(out: Path, k: int, fields: dict) -> Path:
    path = out / FOLDER / f"{k:07d}.npz"
    tmp = path.with_name(path.stem + ".tmp.npz")
    np.savez(tmp, **{key: np.asarray(value) for key, value in fields.items()})
    os.replace(tmp, path)
    return path


def finished_parts(out: Path) -> dict[int, Path]:
    """Problem index -> part file, for every finished problem (temporary files excluded)."""
    return {int(p.name[:-4]): p for p in (out / FOLDER).glob("*.npz") if not p.name.endswith(".tmp.npz")}


def part_status(path: Path) -> str:
    with np.load(path) as f:
        return str(f["status"])
