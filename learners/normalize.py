"""Observation and goal normalisation statistics, computed once from the training split."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np
from flax import struct

# Added to the standard deviation so constant dimensions stay finite (robomimic does the same).
STD_EPS = 1e-3


@struct.dataclass
class NormStats:
    """Per-dimension mean and standard deviation of observations and goals (units of the data)."""

    obs_mean: jnp.ndarray
    obs_std: jnp.ndarray
    goal_mean: jnp.ndarray
    goal_std: jnp.ndarray

    def obs(self, obs):
        return (obs - self.obs_mean) / self.obs_std

    def goal(self, goal):
        return (goal - self.goal_mean) / self.goal_std

    def to_json(self) -> dict[str, list[float]]:
        return {name: np.asarray(getattr(self, name)).tolist() for name in _FIELDS}

    @classmethod
    def from_json(cls, record: dict[str, list[float]]) -> "NormStats":
        return cls(**{name: jnp.asarray(record[name], jnp.float32) for name in _FIELDS})


_FIELDS = ("obs_mean", "obs_std", "goal_mean", "goal_std")


def compute_stats(obs: np.ndarray, goal: np.ndarray, enabled: bool = True) -> NormStats:
    """Statistics of `obs` (N, Do) and `goal` (N, Dg); identity (0, 1) when not `enabled`."""
    def stats(x):
        if not enabled:
            return np.zeros(x.shape[1], np.float32), np.ones(x.shape[1], np.float32)
        x = x.astype(np.float64)
        return x.mean(0).astype(np.float32), (x.std(0) + STD_EPS).astype(np.float32)

    (om, osd), (gm, gsd) = stats(obs), stats(goal)
    return NormStats(jnp.asarray(om), jnp.asarray(osd), jnp.asarray(gm), jnp.asarray(gsd))
