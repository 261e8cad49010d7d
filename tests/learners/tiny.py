"""Tiny configurations for tests (small networks, 20-step epochs: fast to compile on a CPU)."""

from __future__ import annotations

import numpy as np

from learners import default_config, seed_keys, with_overrides
from learners.train import programs, spec_of

# Every test with the same algorithm and seed count shares one compiled epoch program.
TINY = {
    "bc-rnn": {"algo.hidden_dim": "16", "algo.batch_size": "32", "algo.learning_rate": "3e-3"},
    "bcq": {"algo.critic_layers": "[16, 16]", "algo.vae_layers": "[16, 16]",
            "algo.actor_layers": "[16, 16]", "algo.batch_size": "32",
            "algo.num_action_samples_act": "20"},
}
LOOP = {"steps_per_epoch": "20", "valid_batches": "2"}


def tiny_config(algo: str, path: str, **fields):
    """The paper configuration of `algo` with tiny networks and 20-step epochs."""
    return with_overrides(default_config(algo, path, **fields), {**TINY[algo], **LOOP})


def tiny_overrides(algo: str) -> list[str]:
    """The same settings as `--set` arguments of the CLI."""
    return [f"{k}={v}" for k, v in {**TINY[algo], **LOOP}.items()]


def train_epochs(config, dataset, epochs: int, keys=None):
    """Runners after `epochs` epochs of the host-loop programs, and per-epoch metrics (epochs, S)."""
    progs = programs(config, dataset.action_dim)
    runners, data = progs.start(seed_keys(config) if keys is None else keys, spec_of(dataset), dataset.data)
    history = []
    for _ in range(epochs):
        runners, metrics = progs.epoch(runners, data)
        history.append(metrics)
    return runners, {k: np.stack([np.asarray(m[k]) for m in history]) for k in history[0]}
