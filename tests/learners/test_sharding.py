"""Seeds split over devices (learners.sharding): the same losses, states and checkpoints as on one
device, resumable on another device count, and no communication between devices."""

from __future__ import annotations

import csv

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners import LearnerError
from learners.sharding import data_parallel
from tests.multi_device import load, run_check

TOL = {"rtol": 2e-5, "atol": 2e-6}  # losses: as for vmapped vs sequential seeds (test_seeds.py)
STATE_RTOL = 1e-4  # per leaf, |a - b| / |b|: float32 rounding that 60 Adam steps carry along


def test_map_is_vmap_on_one_device_and_checks_its_arguments():
    parallel = data_parallel(1)
    assert parallel.padded(5) == 5 and parallel.size == 1
    double = jax.jit(parallel.map(lambda x, y: x * y, in_axes=(0, None)))
    np.testing.assert_array_equal(double(jnp.arange(3.0), 2.0), [0.0, 2.0, 4.0])
    with pytest.raises(ValueError, match="in_axes"):
        parallel.map(lambda x: x, in_axes=(1,))
    with pytest.raises(LearnerError, match="visible"):
        data_parallel(len(jax.devices()) + 1)


def _losses(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(r["epoch"], r["seed"]) for r in rows], np.array([[float(r[k]) for k in sorted(r) if "loss" in k]
                                                             for r in rows])


def test_training_on_four_devices_matches_one_device_and_resumes_on_three(toy_path, tmp_path):
    facts = run_check("train", tmp_path, toy_path)
    assert len(facts["one_devices"]) == 1 and len(facts["many_devices"]) == 3 and facts["resumed_from"] == 2
    assert facts["checkpoints"] == ["1", "2", "3"]
    assert facts["rows_per_device"] == [1], "4 seeds on 4 devices: one seed each"
    assert facts["collectives"] == [], "devices must not communicate during an epoch"
    one_rows, one = _losses(tmp_path / "one" / "losses.csv")
    many_rows, many = _losses(tmp_path / "many" / "losses.csv")
    assert one_rows == many_rows == [(str(e), str(s)) for e in range(1, 4) for s in range(4)]
    np.testing.assert_allclose(many, one, **TOL)
    one_state = load(tmp_path / "one_state.npz")
    for name in ("many_state.npz", "many_loaded.npz"):
        other = load(tmp_path / name)
        assert other.keys() == one_state.keys()
        for k, want in one_state.items():
            got, want = other[k].astype(float), want.astype(float)
            assert got.shape == want.shape, (name, k)  # 4 seeds: no padding saved
            error = np.linalg.norm(got - want) / max(np.linalg.norm(want), 1e-12)
            assert error < STATE_RTOL, (name, k, error)
