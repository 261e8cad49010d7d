"""The evaluator with policies (or, for the scripted push, instances) split over devices gives the
results of one device, for any chunking (of policies and of instances) and device counts that do not
divide the batch."""

from __future__ import annotations

import numpy as np
import pytest

from mjx_tamp.evaluate.instances import reference_instances
from tests.multi_device import load, run_check

FIELDS = ("reached", "steps", "final_distance_m", "final_success", "failed")


def _assert_same(a: dict, b: dict, fields=FIELDS):
    for k in fields:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_split_policies_and_instances_give_the_one_device_results(tmp_path):
    run_check("evaluate-toy", tmp_path)
    one = load(tmp_path / "bcq_1.npz")
    assert one["final_distance_m"].shape == (5, 3)
    assert len(np.unique(one["final_distance_m"].round(6))) > 5, "policies and instances differ"
    _assert_same(load(tmp_path / "bcq_4.npz"), one)
    _assert_same(load(tmp_path / "bcq_4_chunks.npz"), one)
    _assert_same(load(tmp_path / "bcq_1_split.npz"), one)
    scripted = load(tmp_path / "scripted_1.npz")
    assert scripted["final_distance_m"].shape == (1, 3)
    _assert_same(load(tmp_path / "scripted_4.npz"), scripted)
    split = load(tmp_path / "scripted_1_split.npz")  # another batch size: distances may differ in the last bit
    _assert_same(split, scripted, ("reached", "steps", "final_success", "failed"))
    np.testing.assert_allclose(split["final_distance_m"], scripted["final_distance_m"], rtol=1e-6)


@pytest.mark.slow
def test_mjx_evaluation_of_a_run_is_the_same_on_four_devices(tmp_path, toy_path):
    path = reference_instances(2, seed=0, horizon=3).save(tmp_path / "instances.npz")
    run_check("evaluate-mjx", tmp_path, toy_path, str(path))
    one, many = load(tmp_path / "run_1.npz"), load(tmp_path / "run_4.npz")
    assert one["success"].shape == (2, 3, 2)  # checkpoints × seeds × instances
    _assert_same(many, one, ("epochs", "success", "final_success", "steps", "failed"))
    np.testing.assert_allclose(many["final_distance_m"], one["final_distance_m"], rtol=1e-5, atol=1e-6)
