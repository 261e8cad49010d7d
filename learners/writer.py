"""Write episodes as a robomimic-format HDF5 file (the layout of learners/schema.py).

An episode is a dict of per-step arrays: every key of `schema.OBS_KEYS + schema.GOAL_KEYS` with T + 1
rows (observations before and after each step), `actions` (T, 7), `rewards` (T,) and `states`
(T + 1 rows, or T). The file is written to a temporary name and renamed, so a reader never sees a
half-written file.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path

import h5py
import numpy as np

from learners import schema


def write_episodes(path: str | Path, episodes: Sequence[dict[str, np.ndarray]], env_args: dict,
                   valid_fraction: float = 0.1, seed: int = 0, demo_attrs: list[dict] | None = None) -> int:
    """Write `episodes` as demo_0..demo_{n-1} with a seeded train/valid split; returns the transitions.
    Episodes are read one at a time (`episodes[i]`), so a lazy sequence keeps memory flat."""
    path = Path(path)
    names = [f"demo_{i}" for i in range(len(episodes))]
    n_valid = max(1, round(valid_fraction * len(episodes))) if len(episodes) > 1 else 0
    order = np.random.default_rng(seed).permutation(len(episodes))
    total = 0
    tmp = path.with_name(path.name + ".tmp")
    with h5py.File(tmp, "w") as f:
        data = f.create_group("data")
        data.attrs["env_args"] = json.dumps(env_args)
        for i, name in enumerate(names):
            group = data.create_group(name)
            total += _write_demo(group, episodes[i])
            for key, value in (demo_attrs[i] if demo_attrs else {}).items():
                group.attrs[key] = value
        data.attrs["total"] = total
        mask = f.create_group("mask")
        mask[schema.TRAIN_FILTER] = np.array(sorted((names[i] for i in order[n_valid:]), key=_index), dtype="S")
        mask[schema.VALID_FILTER] = np.array(sorted((names[i] for i in order[:n_valid]), key=_index), dtype="S")
    os.replace(tmp, path)
    return total


def _index(name: str) -> int:
    return int(name[5:])


def _write_demo(g: h5py.Group, ep: dict[str, np.ndarray]) -> int:
    """One demo's datasets; returns its transitions."""
    n = len(ep["actions"])
    g.attrs["num_samples"] = n
    for key in schema.OBS_KEYS + schema.GOAL_KEYS:
        g[f"obs/{key}"] = ep[key][:n].astype(np.float32)
        g[f"next_obs/{key}"] = ep[key][1:n + 1].astype(np.float32)
    g["actions"] = ep["actions"].astype(np.float32)
    g["rewards"] = ep["rewards"].astype(np.float32)
    dones = np.zeros(n, np.int64)
    dones[-1] = 1
    g["dones"] = dones
    g["states"] = ep["states"][:n]
    return n
