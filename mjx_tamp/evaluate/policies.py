"""Policies as the evaluator sees them: `act(params, obs, goal, carry, key) -> (action, carry)` and
`initial_carry(batch_shape) -> carry`, all pure (the learners' interface, learners/learner.py).

The scripted push fits the same interface: its params are one instance's action sequence and its carry
is the step count; after its last real action it holds still (zeros).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import jax.numpy as jnp


@dataclass(frozen=True)
class Policy:
    name: str
    act: Callable[..., Any]
    initial_carry: Callable[..., Any]
    per_instance_params: bool = False  # params carry an instance axis (the scripted push) rather than a seed axis


def scripted_policy() -> Policy:
    def act(params, obs, goal, carry, key=None):
        actions, steps = params["actions"], params["steps"]
        t = jnp.minimum(carry, actions.shape[0] - 1)
        action = jnp.where(carry < steps, actions[t], 0.0)
        return action, carry + 1

    def initial_carry(batch_shape=()):
        return jnp.zeros(batch_shape, jnp.int32)

    return Policy("scripted", act, initial_carry, per_instance_params=True)


def learned_policy(learner) -> Policy:
    """Wrap a `learners.Learner` (from a checkpoint: `learners.checkpoint.load_checkpoint`)."""
    return Policy(learner.name, learner.act, learner.initial_carry)
