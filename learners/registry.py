"""Algorithm names → configuration classes and learner factories."""

from __future__ import annotations

from learners import bc_rnn, bcq, schema
from learners.errors import LearnerError
from learners.learner import Learner

ALGORITHMS = {
    bc_rnn.BCRNNConfig.name: (bc_rnn.BCRNNConfig, bc_rnn.make),
    bcq.BCQConfig.name: (bcq.BCQConfig, bcq.make),
}


def config_class(name: str):
    if name not in ALGORITHMS:
        raise LearnerError(f"unknown algorithm {name!r}; choose one of {sorted(ALGORITHMS)}")
    return ALGORITHMS[name][0]


def make_learner(algo_config, action_dim: int = schema.ACTION_DIM) -> Learner:
    """The learner for an algorithm configuration (BCRNNConfig or BCQConfig)."""
    return ALGORITHMS[algo_config.name][1](algo_config, action_dim)
