"""The MJX backend records the pushes that MuJoCo C records, within physics tolerance."""

import h5py
import numpy as np
import pytest

from mjx_tamp.collect.collector import CollectConfig, collect
from tests.collect.conftest import BUDGET_S, DEMOS, SEED


@pytest.mark.slow
def test_mjx_backend_records_what_mujoco_records(reference_run, tmp_path):
    ref_out, ref = reference_run
    record = collect(tmp_path, CollectConfig(demos=DEMOS, seed=SEED, budget_s=BUDGET_S, backend="mjx", mjx_batch=4),
                     progress=False)
    assert record["backend"] == "mjx"
    assert (record["demos"], record["problems"]) == (ref["demos"], ref["problems"])
    object_m, final_m = [], []
    with h5py.File(ref_out / "demos.hdf5") as cpu, h5py.File(tmp_path / "demos.hdf5") as mjx:
        for i in range(DEMOS):
            a, b = cpu[f"data/demo_{i}"], mjx[f"data/demo_{i}"]
            assert (a.attrs["problem"], a.attrs["raw_steps"]) == (b.attrs["problem"], b.attrs["raw_steps"])
            n_a, n_b = a.attrs["num_samples"], b.attrs["num_samples"]
            assert abs(n_a - n_b) <= max(5, 0.1 * n_a)  # pruned where the block stops
            n = min(n_a, n_b)
            np.testing.assert_array_equal(a["actions"][:n], b["actions"][:n])
            ee_m = np.linalg.norm(a["obs/eef_pos"][:n] - b["obs/eef_pos"][:n], axis=1)
            assert ee_m.max() < 1e-3  # an action off by one step would be 2.5 mm away
            object_m += list(np.linalg.norm(a["obs/object_pos"][:n] - b["obs/object_pos"][:n], axis=1))
            final_m.append(np.linalg.norm(a["obs/goal_pos"][0] - b["obs/goal_pos"][0]))
            assert b["states"].dtype == a["states"].dtype
    # Block contact is sensitive: MJX (float32) and MuJoCo C may part ways on one push in a few (one of
    # these 3 ended 6.7 cm apart after the planner changes of 2026-12-13), while the arm tracks to under a millimetre.
    assert np.median(object_m) < 0.01 and np.median(final_m) < 0.02 and max(final_m) < 0.10, (np.median(object_m), final_m)
