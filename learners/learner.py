"""The pure-function interface every learner implements, as one small record."""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

from flax import struct

from learners.normalize import NormStats


@struct.dataclass
class Spec:
    """What `init` needs to know about the data: input widths (static) and normalisation statistics."""

    norm: NormStats
    obs_dim: int = struct.field(pytree_node=False)
    goal_dim: int = struct.field(pytree_node=False)


@dataclasses.dataclass(frozen=True)
class Learner:
    """Pure functions of one algorithm with its configuration closed over.

    All take raw (unnormalised) observations and goals; the learner normalises with the statistics
    held in its state. Every function is jittable and vmappable; `act` also runs inside `lax.scan`.

    - init(key, spec) -> state
    - update(state, batch) -> (state, metrics)          one gradient step; metrics["loss"] is a scalar
    - evaluate(state, batch, key) -> metrics             the same losses without updating
    - sample(key, data, rows) -> batch                   a training minibatch from `data` at `rows`
    - policy(state) -> params                            what `act` needs (networks + norm stats)
    - act(params, obs, goal, carry, key) -> (action, carry)   obs (*B, Do), goal (*B, Dg) → (*B, A)
    - initial_carry(batch_shape) -> carry                 the carry of a fresh episode
    """

    name: str
    init: Callable[..., Any]
    update: Callable[..., Any]
    evaluate: Callable[..., Any]
    sample: Callable[..., Any]
    policy: Callable[..., Any]
    act: Callable[..., Any]
    initial_carry: Callable[..., Any]
