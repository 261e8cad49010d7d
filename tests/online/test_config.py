"""Online configuration: defaults from the issue, overrides, JSON round trip, refused settings."""

from __future__ import annotations

import pytest

from mjx_tamp.online.config import OnlineConfig, OnlineConfigError, from_json, to_json, with_overrides


def test_defaults_are_rl_zoo_fetchpush_and_the_issue_runs():
    c = OnlineConfig(instances="x.npz")
    assert (c.tqc.hidden, c.tqc.n_critics, c.tqc.n_quantiles, c.tqc.drop_per_net) == ((512, 512, 512), 2, 25, 2)
    assert (c.tqc.learning_rate, c.tqc.tau, c.tqc.gamma, c.tqc.batch_size) == (1e-3, 0.05, 0.95, 2048)
    assert (c.her.buffer_size, c.her.n_sampled_goal, c.her.relabel_prob) == (1_000_000, 4, 0.8)
    assert c.episodes * c.horizon == 1_000_000 and c.checkpoint_every == 500
    assert c.rounds == 100 and c.update_to_data == 0.25


def test_overrides_and_json_round_trip():
    c = with_overrides(OnlineConfig(instances="x.npz"), {"tqc.hidden": "[64, 64]", "envs": "8", "episodes": "16",
                                                          "checkpoint_every": "8"})
    assert c.tqc.hidden == (64, 64) and c.envs == 8
    assert from_json(to_json(c)) == c
    with pytest.raises(OnlineConfigError, match="no configuration field 'tqc.width'"):
        with_overrides(c, {"tqc.width": "3"})


@pytest.mark.parametrize("fields, message", [
    ({"episodes": 150}, "multiple of envs"),
    ({"checkpoint_every": 250}, "multiple of envs"),
    ({"envs": 0}, "at least 1"),
    ({"updates_per_step": -1}, "at least 0"),
])
def test_refused(fields, message):
    with pytest.raises(OnlineConfigError, match=message):
        OnlineConfig(instances="x.npz", **fields)
