"""The real training round and host loop on the point toy: TQC + HER learns, resumes, stops on NaN."""

from __future__ import annotations

import csv

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from flax import struct

from learners.errors import NonFiniteLossError
from learners.tqc_checkpoint import load_tqc_checkpoint
from mjx_tamp.env.state import TaskState
from mjx_tamp.online import OnlineConfigError, fit
from mjx_tamp.online.program import programs

from tests.online.toy import NoContacts, PointEnv, PointState, rollout_success, sample_instances, toy_config

LEARN = {"tqc.init_ent_coef": 0.05}  # the toy's episodes are short: start with less entropy bonus


@pytest.fixture(scope="module")
def toy_programs():
    return programs(toy_config(**LEARN), PointEnv(), NoContacts(), sample_instances(256))


def _rows(run):
    with open(run / "metrics.csv") as f:
        return list(csv.DictReader(f))


def test_tqc_her_learns_to_reach_goals(toy_programs, tmp_path):
    config = toy_config(episodes=320, **LEARN)  # 20 rounds of 16 episodes, 1,200 gradient steps
    result = fit(config, toy_programs, tmp_path / "run", progress=False)
    rows = _rows(tmp_path / "run")
    assert [int(r["epoch"]) for r in rows] == list(range(1, 21))
    random_rate = float(rows[0]["success_rate"])  # round 1 acts uniformly at random
    params = load_tqc_checkpoint(tmp_path / "run").policy_params()
    held_out = rollout_success(toy_programs.tqc, jax.tree.map(lambda x: x[0], params),
                               sample_instances(200, seed=1), config.horizon).mean()
    assert random_rate < 0.3 and held_out > 0.9, (random_rate, held_out)
    assert float(rows[0]["updates"]) == 0 and float(rows[1]["updates"]) == config.updates_per_step * config.horizon
    assert [p.rsplit("/", 1)[1] for p in result.checkpoints] == ["160", "320"]


class Interrupt(Exception):
    pass


def test_interrupted_run_resumes_where_it_stopped(toy_programs, tmp_path):
    config = toy_config(episodes=64, checkpoint_every=32, **LEARN)

    def stop_at_round_3(round_, metrics):
        if round_ == 3:
            raise Interrupt

    with pytest.raises(Interrupt):
        fit(config, toy_programs, tmp_path / "run", progress=False, on_round=stop_at_round_3)
    resumed = fit(config, toy_programs, tmp_path / "run", progress=False)
    straight = fit(config, toy_programs, tmp_path / "straight", progress=False)
    assert resumed.resumed_from == 32 and straight.resumed_from is None
    jax.tree.map(np.testing.assert_array_equal, resumed.state, straight.state)
    assert [(int(r["epoch"]), int(r["seed"])) for r in _rows(tmp_path / "run")] == [(e, 0) for e in range(1, 5)]
    with pytest.raises(OnlineConfigError, match="different configuration.*seeds"):
        fit(toy_config(episodes=64, checkpoint_every=32, seeds=2, **LEARN), toy_programs, tmp_path / "run",
            progress=False)


@struct.dataclass
class HiddenState:
    task: TaskState
    p: jnp.ndarray  # the point's true observation


class NaNAtSecondStep:
    """The point toy, but its observation is NaN at step 2 for goals with x > 0: the buffer gets NaNs."""

    point = PointEnv()

    def reset(self, instance):
        state = self.point.reset(instance)
        return HiddenState(state.task, state.task.obs)

    def step(self, state, action):
        task = self.point.step(PointState(state.task.replace(obs=state.p)), action).task
        bad = (task.goal[0] > 0) & (task.t == 2)
        return HiddenState(task.replace(obs=jnp.where(bad, jnp.nan, task.obs)), task.obs)


def test_nan_stops_training_and_keeps_the_last_good_checkpoint(tmp_path):
    config = toy_config(episodes=64, checkpoint_every=16, **LEARN)
    progs = programs(config, NaNAtSecondStep(), NoContacts(), sample_instances(64))
    with pytest.raises(NonFiniteLossError, match="round 2 for seeds \\[0\\]") as err:
        fit(config, progs, tmp_path / "run", progress=False)
    assert err.value.last_checkpoint.endswith("checkpoints/16")
    assert load_tqc_checkpoint(tmp_path / "run").epoch == 16
