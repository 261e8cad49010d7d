"""Collection from real TAMP problems (a few seconds per demo on a 2-core CPU)."""

import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from mjx_tamp.cli import main
from mjx_tamp.collect.collector import CollectConfig, collect
from mjx_tamp.errors import MjxTampError
from tests.collect.conftest import DEMOS


def _arrays(path):
    with h5py.File(path, "r") as f:
        out = {}
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
        return out


def test_dataset_is_robomimic_layout_with_relabeled_goals(reference_run):
    out, record = reference_run
    assert record["demos"] == DEMOS and record["transitions"] > 0
    with h5py.File(out / "demos.hdf5", "r") as f:
        assert f["data"].attrs["total"] == record["transitions"]
        assert len(f["mask/train"]) + len(f["mask/valid"]) == DEMOS
        for i in range(DEMOS):
            d = f[f"data/demo_{i}"]
            n = d.attrs["num_samples"]
            assert d["actions"].shape == (n, 7) and np.all(np.abs(d["actions"][()]) <= 1.0)
            np.testing.assert_allclose(d["obs/goal_pos"][()], np.tile(d["next_obs/object_pos"][-1], (n, 1)))
            assert d["dones"][-1] == 1 and d["dones"][()].sum() == 1
            assert abs(d["rewards"][-1]) < 1e-6
            assert "scripted_success" in d.attrs and d.attrs["tamp_goal"].shape == (3,)


def test_sigkill_and_rerun_gives_the_same_dataset(reference_run, tmp_path):
    ref_out, _ = reference_run
    cmd = [sys.executable, "-m", "mjx_tamp.cli", "collect", "--demos", str(DEMOS), "--seed", "1", "--budget", "20",
           "--out", str(tmp_path), "--json"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 300
    while not list((tmp_path / "parts").glob("*.npz")) and time.time() < deadline:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = list((tmp_path / "parts").glob("*.npz"))
    assert finished, "the collector should have finished a problem before it was killed"
    assert not (tmp_path / "demos.hdf5").exists()
    assert main(["collect", "--demos", str(DEMOS), "--seed", "1", "--budget", "20", "--out", str(tmp_path), "--json"]) == 0
    ours, theirs = _arrays(tmp_path / "demos.hdf5"), _arrays(ref_out / "demos.hdf5")
    assert ours.keys() == theirs.keys()
    for key in ours:
        np.testing.assert_array_equal(ours[key], theirs[key])


def test_fewer_demos_from_a_larger_collection_count_only_their_problems(reference_run, tmp_path):
    ref_out, ref = reference_run
    shutil.copytree(ref_out, tmp_path, dirs_exist_ok=True)
    record = collect(tmp_path, CollectConfig(demos=1, seed=1, budget_s=20.0), progress=False)
    with h5py.File(ref_out / "demos.hdf5", "r") as f:
        first_problem = int(f["data/demo_0"].attrs["problem"])
    assert first_problem + 1 < ref["problems"], "the reference should have problems after its first demo"
    assert (record["demos"], record["problems"]) == (1, first_problem + 1)
    ours, theirs = _arrays(tmp_path / "demos.hdf5"), _arrays(ref_out / "demos.hdf5")
    for key in (k for k in ours if k.startswith("data/demo_0/")):
        np.testing.assert_array_equal(ours[key], theirs[key])


def test_other_settings_in_the_same_folder_are_refused(reference_run):
    out, _ = reference_run
    with pytest.raises(MjxTampError, match="collected with"):
        collect(out, CollectConfig(demos=DEMOS, seed=2), progress=False)
    with pytest.raises(MjxTampError, match="collected with"):
        collect(out, CollectConfig(demos=DEMOS, seed=1, budget_s=20.0, backend="mjx"), progress=False)


@pytest.mark.parametrize("change, message", [
    ({"backend": "gpu"}, "backend must be one of"), ({"workers": 0}, ">= 1"), ({"mjx_batch": 0}, ">= 1"),
    ({"give_up_after": 0}, ">= 1"),
])
def test_bad_settings_raise_before_any_work(tmp_path, change, message):
    with pytest.raises(MjxTampError, match=message):
        collect(tmp_path, CollectConfig(demos=1, **change), progress=False)
    assert not (tmp_path / "collect_config.json").exists()


def test_dataset_check_accepts_the_collection_and_rejects_a_broken_file(reference_run, tmp_path, capsys):
    out, record = reference_run
    assert main(["dataset", "check", str(out / "demos.hdf5"), "--json"]) == 0
    broken = tmp_path / "broken.hdf5"
    with h5py.File(out / "demos.hdf5", "r") as src, h5py.File(broken, "w") as dst:
        src.copy("data", dst)
        src.copy("mask", dst)
        del dst["data/demo_0/actions"]
        dst["data/demo_0/actions"] = np.full((int(dst["data/demo_0"].attrs["num_samples"]), 7), np.nan, np.float32)
    capsys.readouterr()
    assert main(["dataset", "check", str(broken), "--json"]) == 1
    assert "demo_0" in capsys.readouterr().out


def test_dataset_check_rejects_a_block_below_the_table_top(reference_run, tmp_path, capsys):
    out, _ = reference_run
    fallen = tmp_path / "fallen.hdf5"
    with h5py.File(out / "demos.hdf5", "r") as src, h5py.File(fallen, "w") as dst:
        src.copy("data", dst)
        src.copy("mask", dst)
        dst["data/demo_1/obs/object_pos"][3:, 2] = -2.0
    capsys.readouterr()
    assert main(["dataset", "check", str(fallen)]) == 1
    assert "demo_1: from step 3 the block is below the table top" in capsys.readouterr().out
