"""The synthetic writer follows the schema; loading validates files and builds splits and stats."""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from learners import DataConfig, LearnerError, load_dataset, write_synthetic
from learners import schema


def _demos(f):
    return [f["data"][n] for n in sorted(f["data"], key=lambda n: int(n[5:]))]


def test_synthetic_file_has_the_robomimic_layout(toy_path):
    with h5py.File(toy_path) as f:
        demos = _demos(f)
        assert f["data"].attrs["total"] == sum(g.attrs["num_samples"] for g in demos)
        assert "env_name" in f["data"].attrs["env_args"]
        for g in demos:
            t = g.attrs["num_samples"]
            for key in (*schema.OBS_KEYS, *schema.GOAL_KEYS):
                assert g["obs"][key].shape == g["next_obs"][key].shape == (t, schema.KEY_DIMS[key])
                assert g["obs"][key].dtype == np.float32
            assert g["actions"].shape == (t, schema.ACTION_DIM) and np.abs(g["actions"][()]).max() <= 1
            assert g["rewards"].shape == (t,) and g["states"].dtype == np.float64
            assert g["dones"][-1] == 1 and g["dones"][:-1].sum() == 0
            # The relabeled goal is constant and equals the final object position.
            goal = g["obs/goal_pos"][()]
            np.testing.assert_allclose(goal, np.broadcast_to(goal[0], goal.shape))
            np.testing.assert_allclose(g["next_obs/object_pos"][-1], goal[0], atol=1e-6)
            np.testing.assert_array_equal(g["obs/object_pos"][1:], g["next_obs/object_pos"][:-1])
        train = {n.decode() for n in f["mask/train"][()]}
        valid = {n.decode() for n in f["mask/valid"][()]}
        assert not train & valid and train | valid == set(f["data"]) and len(valid) == 3


def test_synthetic_demo_length_matches_the_paper(tmp_path):
    # The paper: 83,342 transitions for 1000 demos.
    total = write_synthetic(str(tmp_path / "d.h5"), demos=300, seed=1)
    assert 78 < total / 300 < 89


def test_load_builds_splits_windows_index_and_train_stats(toy_path):
    ds = load_dataset(DataConfig(toy_path))
    d = ds.data
    assert (ds.obs_dim, ds.goal_dim, ds.action_dim) == (14, 3, 7)
    assert (ds.train_demos, ds.valid_demos) == (27, 3)
    n = ds.transitions
    assert sorted(np.concatenate([d.train_idx, d.valid_idx]).tolist()) == list(range(n))
    last = np.asarray(d.last)
    assert np.all(np.asarray(d.dones)[last] == 1) and np.all(last >= np.arange(n))
    np.testing.assert_array_equal(np.asarray(d.goal), np.asarray(d.goal)[last])
    with h5py.File(toy_path) as f:
        train = [n.decode() for n in f["mask/train"][()]]
        obs = np.concatenate([np.concatenate([f[f"data/{n}/obs/{k}"][()] for k in schema.OBS_KEYS], 1)
                              for n in train]).astype(np.float64)
    np.testing.assert_allclose(ds.norm.obs_mean, obs.mean(0), atol=1e-5)
    np.testing.assert_allclose(ds.norm.obs_std, obs.std(0) + 1e-3, rtol=1e-4)
    assert load_dataset(DataConfig(toy_path), next_obs=False).data.next_obs is None


def test_normalisation_can_be_disabled(toy_path):
    norm = load_dataset(DataConfig(toy_path, normalize=False)).norm
    np.testing.assert_array_equal(norm.obs_mean, 0.0)
    np.testing.assert_array_equal(norm.goal_std, 1.0)


def _set(path, key, value):
    del path[key]
    path[key] = value


BROKEN = {
    "wrong width": (lambda f: _set(f["data/demo_0/obs"], "object_pos",
                                   np.zeros((f["data/demo_0"].attrs["num_samples"], 2), np.float32)), "shape"),
    "wrong length": (lambda f: _set(f["data/demo_1"], "actions", np.zeros((3, 7), np.float32)), "shape"),
    "empty demo": (lambda f: f["data/demo_2"].attrs.__setitem__("num_samples", 0), "empty"),
    "NaN": (lambda f: f["data/demo_3/actions"].__setitem__((0, 0), np.nan), "NaN"),
    "inf obs": (lambda f: f["data/demo_3/next_obs/eef_pos"].__setitem__((1, 2), np.inf), "NaN or infinite"),
    "actions out of range": (lambda f: f["data/demo_4/actions"].__setitem__((0, 1), 1.5), r"\[-1, 1\]"),
    "missing mask": (lambda f: f.__delitem__("mask/valid"), "mask/valid"),
    "empty mask": (lambda f: _set(f["mask"], "valid", np.array([], dtype="S")), "empty"),
    "overlapping masks": (lambda f: _set(f["mask"], "valid", f["mask/train"][:2]), "both"),
    "unknown demo in mask": (lambda f: _set(f["mask"], "valid", np.array([b"demo_999"])), "demo_999"),
    "total mismatch": (lambda f: f["data"].attrs.__setitem__("total", 7), "total"),
    "missing key": (lambda f: f.__delitem__("data/demo_5/obs/goal_pos"), "goal_pos"),
    "no data group": (lambda f: f.__delitem__("data"), "no 'data' group"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_broken_datasets_raise_clear_errors(toy_path, tmp_path, case):
    mutate, message = BROKEN[case]
    path = tmp_path / "broken.h5"
    shutil.copy(toy_path, path)
    with h5py.File(path, "r+") as f:
        mutate(f)
    with pytest.raises(LearnerError, match=message):
        load_dataset(DataConfig(str(path)))


def test_not_an_hdf5_file(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("not a dataset")
    with pytest.raises(LearnerError, match="cannot open"):
        load_dataset(DataConfig(str(path)))


def test_configurable_keys(toy_path):
    ds = load_dataset(DataConfig(toy_path, obs_keys=("eef_pos", "object_pos"), goal_keys=("goal_pos",)))
    assert ds.obs_dim == 6
    with pytest.raises(LearnerError, match="gripper_qpos"):
        load_dataset(DataConfig(toy_path, obs_keys=("eef_pos", "gripper_qpos")))
