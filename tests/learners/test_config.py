"""Configurations: the paper's defaults, JSON round trip, typed overrides."""

from __future__ import annotations

import pytest

from learners import BCQConfig, BCRNNConfig, LearnerError, default_config, with_overrides
from learners.config import from_json, to_json


def test_defaults_are_robomimic_mg_settings():
    rnn = BCRNNConfig()
    assert (rnn.hidden_dim, rnn.num_layers, rnn.seq_len) == (400, 2, 10)
    assert (rnn.learning_rate, rnn.batch_size) == (1e-4, 100)
    bcq = BCQConfig()
    assert bcq.critic_layers == bcq.vae_layers == bcq.actor_layers == (300, 400)
    assert (bcq.critic_ensemble, bcq.ensemble_weight, bcq.discount, bcq.target_tau) == (2, 0.75, 0.99, 5e-3)
    assert (bcq.latent_dim, bcq.kl_weight, bcq.perturbation_scale) == (14, 0.5, 0.05)
    assert bcq.critic_lr == bcq.vae_lr == bcq.actor_lr == 1e-3
    assert (bcq.num_action_samples, bcq.num_action_samples_act, bcq.batch_size) == (10, 100, 100)
    run = default_config("bcq", "d.h5")
    assert (run.epochs, run.steps_per_epoch, run.checkpoint_every) == (2000, 100, 50)


@pytest.mark.parametrize("algo", ["bc-rnn", "bcq"])
def test_json_round_trip(algo):
    config = default_config(algo, "d.h5", seeds=3)
    assert from_json(to_json(config)) == config


def test_overrides_are_typed():
    config = with_overrides(default_config("bcq", "d.h5"),
                            {"algo.critic_layers": "[32, 32]", "algo.discount": "1", "epochs": "5",
                             "data.goal_keys": '["object_pos"]'})
    assert config.algo.critic_layers == (32, 32) and config.algo.discount == 1.0
    assert config.epochs == 5 and config.data.goal_keys == ("object_pos",)
    for bad, message in [({"algo.hidden_dim": "3"}, "no configuration field"),
                         ({"epochs": "many"}, "not of type"), ({"seeds": "0"}, "at least 1"),
                         ({"algo.name": '"bc-rnn"'}, "no configuration field")]:
        with pytest.raises(LearnerError, match=message):
            with_overrides(default_config("bcq", "d.h5"), bad)
    with pytest.raises(LearnerError, match="unknown algorithm"):
        default_config("tqc", "d.h5")


def test_bcq_value_bounds_are_optional_and_checked():
    base = default_config("bcq", "d.h5")
    assert base.algo.value_bounds is None
    bounded = with_overrides(base, {"algo.value_bounds": "[-200, 0]"})
    assert bounded.algo.value_bounds == (-200, 0) and from_json(to_json(bounded)) == bounded
    assert with_overrides(bounded, {"algo.value_bounds": "null"}).algo.value_bounds is None
    for bad in ("[0, -200]", "[1]", '"high"'):
        with pytest.raises(LearnerError, match="value_bounds"):
            with_overrides(base, {"algo.value_bounds": bad})
