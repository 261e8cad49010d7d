"""Online TQC + HER on the MJX push environment, starting every episode from an instance file."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import jax
import jax.numpy as jnp
import numpy as np

from learners.sharding import data_parallel
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.evaluate.instances import load_instances
from mjx_tamp.online.collisions import ContactKinds
from mjx_tamp.online.config import OnlineConfig
from mjx_tamp.online.fit import OnlineResult, fit
from mjx_tamp.online.program import Programs, programs


def push_programs(config: OnlineConfig, devices: int | list | None = 1) -> Programs:
    """The compiled programs for `config`: MJX push envs over the instances of `config.instances`, seeds
    split over `devices` (learners.sharding.data_parallel; None: all)."""
    instances = load_instances(config.instances)
    env = MjxPushEnv(instances.scene(), instances.object_index)
    contacts = ContactKinds(env.scene, env.model, instances.object_index)
    return programs(config, env, contacts, jax.tree.map(jnp.asarray, instances.push_instances()),
                    data_parallel(devices))


def train_online(config: OnlineConfig, out_dir: str | Path, progress: bool = True,
                 on_round: Callable[[int, dict[str, np.ndarray]], None] | None = None,
                 devices: int | list | None = None) -> OnlineResult:
    """Train (or resume) the run `config` in `out_dir` with its seeds split over `devices` (default
    all); see mjx_tamp.online.fit."""
    return fit(config, push_programs(config, devices), out_dir, progress, on_round)
