import numpy as np
import pytest

from mjx_tamp.errors import MjxTampError
from mjx_tamp.evaluate.instances import load_instances
from tests.evaluate.conftest import broken


def test_round_trip_keeps_every_array_and_the_scene(instance_file, known_instances):
    loaded = load_instances(instance_file)
    for name in ("qpos", "ctrl", "p_world_goal", "scripted_actions", "scripted_steps"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(known_instances, name))
    assert loaded.scene_config == known_instances.scene_config
    assert loaded.scene().model().nq == loaded.qpos.shape[1]


def test_missing_and_broken_files_raise_clear_errors(tmp_path, known_instances):
    with pytest.raises(MjxTampError, match="does not exist"):
        load_instances(tmp_path / "nope.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(MjxTampError, match="not an instance file"):
        load_instances(tmp_path / "other.npz")
    nan_goal = known_instances.p_world_goal.copy()
    nan_goal[0, 1] = np.nan
    path = broken(known_instances, p_world_goal=nan_goal).save(tmp_path / "nan.npz")
    with pytest.raises(MjxTampError, match="non-finite"):
        load_instances(path)
    path = broken(known_instances, qpos=known_instances.qpos[:, :-1]).save(tmp_path / "narrow.npz")
    with pytest.raises(MjxTampError, match="do not fit the scene"):
        load_instances(path)
