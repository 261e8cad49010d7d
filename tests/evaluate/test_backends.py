"""The scripted push and a learned policy, evaluated by MJX and by MuJoCo C, give the same verdicts.

Two MJX programs compile here (scripted: vmap over instances; learned: policies × instances),
each a few minutes on a 2-core CPU.
"""

import json

import numpy as np
import pytest

from learners import fit
from mjx_tamp.cli import main
from mjx_tamp.evaluate.run import evaluate_scripted
from tests.evaluate.conftest import HORIZON
from tests.learners.tiny import tiny_config

pytestmark = pytest.mark.slow


def test_scripted_push_verdicts_agree_between_backends(known_instances):
    mjx = evaluate_scripted(known_instances, "mjx", HORIZON)
    cpu = evaluate_scripted(known_instances, "mujoco", HORIZON)
    assert mjx.success.shape == (1, 1, 2)
    assert cpu.success[0, 0].tolist() == [True, False], "the near goal is reached, the far one is not"
    np.testing.assert_array_equal(mjx.success, cpu.success)
    np.testing.assert_array_equal(mjx.final_success, cpu.final_success)
    # The object paths drift apart by centimetres over 1.5 s of pushing (see tests/env/test_backends.py).
    np.testing.assert_allclose(mjx.final_distance_m, cpu.final_distance_m, atol=0.03)
    assert mjx.failed.sum() == 0 and cpu.failed.sum() == 0
    assert 0 < cpu.steps[0, 0, 0] < HORIZON and cpu.steps[0, 0, 1] == HORIZON


def test_cli_evaluates_every_checkpoint_and_seed_of_a_run(tmp_path, instance_file, toy_path, capsys):
    config = tiny_config("bc-rnn", toy_path, seeds=2, epochs=2, checkpoint_every=1)
    fit(config, tmp_path / "run", progress=False)
    records = {}
    for backend in ("mjx", "mujoco"):
        code = main(["evaluate", str(tmp_path / "run"), "--instances", str(instance_file), "--backend", backend,
                     "--horizon", "3", "--out", str(tmp_path / backend), "--json"])
        assert code == 0
        records[backend] = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for record in records.values():
        assert record["epochs"] == [1, 2]
        assert np.array(record["success"]).shape == (2, 2, 2)  # [checkpoint][seed][instance]
        assert record["physics_failures"] == 0
    assert records["mjx"]["success"] == records["mujoco"]["success"]
    assert abs(records["mjx"]["median_final_distance_m"] - records["mujoco"]["median_final_distance_m"]) < 0.03
    rows = (tmp_path / "mjx" / "bc-rnn_episodes.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2 * 2
