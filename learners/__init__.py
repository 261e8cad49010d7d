"""Offline learners in pure JAX: goal-conditioned BC-RNN and BCQ, many seeds in one compiled program.

This package depends on no simulator (nothing from mjx_tamp or planners). Entry points:
`fit(config, out_dir)` trains a resumable run; `make_train(config, dataset)` is the whole training as
one jittable function; `make_learner(algo_config)` gives the pure init/update/act functions;
`load_checkpoint(run_dir)` restores a run for evaluation.
"""

from learners.bc_rnn import BCRNNConfig
from learners.bcq import BCQConfig
from learners.checkpoint import load_checkpoint
from learners.config import TrainConfig, default_config, with_overrides
from learners.dataset import DataConfig, Dataset, load_dataset
from learners.errors import LearnerError, NonFiniteLossError
from learners.fit import FitResult, fit
from learners.learner import Learner, Spec
from learners.registry import ALGORITHMS, make_learner
from learners.synthetic import write_synthetic
from learners.train import make_train, seed_keys

__all__ = [
    "ALGORITHMS", "BCQConfig", "BCRNNConfig", "DataConfig", "Dataset", "FitResult", "Learner",
    "LearnerError", "NonFiniteLossError", "Spec", "TrainConfig", "default_config", "fit",
    "load_checkpoint", "load_dataset", "make_learner", "make_train", "seed_keys", "with_overrides",
    "write_synthetic",
]
