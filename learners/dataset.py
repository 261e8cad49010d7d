"""Robomimic-format HDF5 → validated arrays on the device, loaded once and shared by all seeds.

All demos of the train and valid masks are concatenated into flat per-transition arrays; the splits
are index arrays into them, and `last` gives each transition the index of its demo's final step, so
sequence windows are gathered without storing padded copies.
"""

from __future__ import annotations

import dataclasses
import re

import h5py
import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from learners import schema
from learners.errors import LearnerError
from learners.normalize import NormStats, compute_stats

_DEMO_NAME = re.compile(r"demo_(\d+)$")
_ACTION_TOL = 1e-5  # actions must lie in [-1 - tol, 1 + tol]


@dataclasses.dataclass(frozen=True)
class DataConfig:
    """Which file, keys and splits to read, and whether to normalise observations and goals."""

    path: str = ""
    obs_keys: tuple[str, ...] = schema.OBS_KEYS
    goal_keys: tuple[str, ...] = schema.GOAL_KEYS
    train_filter: str = schema.TRAIN_FILTER
    valid_filter: str = schema.VALID_FILTER
    normalize: bool = True


@struct.dataclass
class Data:
    """Flat transition arrays (N rows) on the device; `next_obs` is None when not loaded."""

    obs: jnp.ndarray        # (N, Do) float32
    goal: jnp.ndarray       # (N, Dg) float32
    actions: jnp.ndarray    # (N, A) float32 in [-1, 1]
    rewards: jnp.ndarray    # (N,) float32
    dones: jnp.ndarray      # (N,) float32
    next_obs: jnp.ndarray | None  # (N, Do) float32
    last: jnp.ndarray       # (N,) int32: row of the final step of the row's demo
    train_idx: jnp.ndarray  # (N_train,) int32 rows of the training split
    valid_idx: jnp.ndarray  # (N_valid,) int32 rows of the validation split


@dataclasses.dataclass(frozen=True)
class Dataset:
    """A loaded dataset: device arrays, normalisation statistics and a summary."""

    data: Data
    norm: NormStats
    train_demos: int
    valid_demos: int

    @property
    def obs_dim(self) -> int:
        return int(self.data.obs.shape[1])

    @property
    def goal_dim(self) -> int:
        return int(self.data.goal.shape[1])

    @property
    def action_dim(self) -> int:
        return int(self.data.actions.shape[1])

    @property
    def transitions(self) -> int:
        return int(self.data.obs.shape[0])


def load_dataset(config: DataConfig, next_obs: bool = True) -> Dataset:
    """Read, validate and move `config.path` to the device; raise LearnerError on a bad file.

    Normalisation statistics come from the training split only.
    """
    try:
        f = h5py.File(config.path, "r")
    except OSError as err:
        raise LearnerError(f"cannot open dataset {config.path!r} as HDF5 ({err}); "
                           "pass a robomimic-format HDF5 file, such as the demos.hdf5 of mjx-tamp collect") from err
    with f:
        reader = _Reader(f, config, next_obs)
        train = reader.mask(config.train_filter)
        valid = reader.mask(config.valid_filter)
        overlap = sorted(set(train) & set(valid))
        if overlap:
            reader.fail(f"demos {overlap[:5]} are in both mask/{config.train_filter} and "
                        f"mask/{config.valid_filter}; re-split the dataset")
        parts = [reader.demo(name) for name in train + valid]
        reader.check_total()
    host = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    lengths = np.array([len(p["actions"]) for p in parts])
    ends = np.cumsum(lengths)
    last = np.repeat(ends - 1, lengths).astype(np.int32)
    n_train = int(ends[len(train) - 1])
    norm = compute_stats(host["obs"][:n_train], host["goal"][:n_train], config.normalize)
    data = Data(
        obs=host["obs"], goal=host["goal"], actions=host["actions"], rewards=host["rewards"],
        dones=host["dones"], next_obs=host.get("next_obs"), last=last,
        train_idx=np.arange(n_train, dtype=np.int32),
        valid_idx=np.arange(n_train, len(last), dtype=np.int32),
    )
    return Dataset(jax.device_put(data), norm, len(train), len(valid))


class _Reader:
    """Checks one open file against the schema and reads demos as float32 arrays."""

    def __init__(self, f: h5py.File, config: DataConfig, next_obs: bool):
        self.f, self.config, self.next_obs = f, config, next_obs
        self.dims: dict[str, int] = dict(schema.KEY_DIMS)
        if "data" not in f:
            self.fail("has no 'data' group; it is not a robomimic-format dataset")

    def fail(self, what: str):
        raise LearnerError(f"dataset {self.config.path}: {what}")

    def mask(self, name: str) -> list[str]:
        key = f"mask/{name}"
        if key not in self.f:
            self.fail(f"has no {key}; split it into train/valid demos first")
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in self.f[key][()]]
        if not names:
            self.fail(f"{key} is empty; the dataset needs demos in both splits")
        for n in names:
            if not _DEMO_NAME.match(n) or n not in self.f["data"]:
                self.fail(f"{key} names {n!r}, which is not a demo_<int> group under data/")
        return sorted(names, key=lambda n: int(n[5:]))

    def check_total(self):
        total = self.f["data"].attrs.get("total")
        found = sum(int(g.attrs.get("num_samples", -1)) for g in self.f["data"].values())
        if total is not None and int(total) != found:
            self.fail(f"data.attrs['total'] = {int(total)} but the demos' num_samples sum to {found}")

    def demo(self, name: str) -> dict[str, np.ndarray]:
        g = self.f["data"][name]
        t = int(g.attrs.get("num_samples", -1))
        if t <= 0:
            self.fail(f"data/{name} is empty (num_samples = {t}); prune empty demos")
        out = {
            "obs": self.stack(g, name, "obs", self.config.obs_keys, t),
            "goal": self.stack(g, name, "obs", self.config.goal_keys, t),
            "actions": self.array(g, name, "actions", (t, schema.ACTION_DIM)),
            "rewards": self.array(g, name, "rewards", (t,)),
            "dones": self.array(g, name, "dones", (t,)),
        }
        if self.next_obs:
            out["next_obs"] = self.stack(g, name, "next_obs", self.config.obs_keys, t)
        if np.abs(out["actions"]).max() > 1.0 + _ACTION_TOL:
            self.fail(f"data/{name}/actions leave [-1, 1] (max |a| = "
                      f"{np.abs(out['actions']).max():.3g}); normalise actions when collecting")
        return out

    def stack(self, g, name: str, group: str, keys: tuple[str, ...], t: int) -> np.ndarray:
        cols = []
        for key in keys:
            if key not in self.dims:
                self.dims[key] = self.width(g, name, group, key)
            cols.append(self.array(g, name, f"{group}/{key}", (t, self.dims[key])))
        return np.concatenate(cols, axis=1)

    def width(self, g, name: str, group: str, key: str) -> int:
        path = f"{group}/{key}"
        if path not in g or g[path].ndim != 2:
            self.fail(f"data/{name}/{path} is missing or not (T, dim); check --obs-keys/--goal-keys")
        return int(g[path].shape[1])

    def array(self, g, name: str, path: str, shape: tuple[int, ...]) -> np.ndarray:
        if path not in g:
            self.fail(f"data/{name} has no {path!r}")
        x = g[path][()]
        if x.shape != shape:
            self.fail(f"data/{name}/{path} has shape {x.shape}, expected {shape} "
                      f"(T = num_samples = {shape[0]})")
        x = x.astype(np.float32)
        if not np.isfinite(x).all():
            self.fail(f"data/{name}/{path} holds NaN or infinite values; drop or repair that demo")
        return x
