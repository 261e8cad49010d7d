import mujoco
import numpy as np

from models.robot import EE_SITE
from mjx_tamp.evaluate.instances import load_instances
from mjx_tamp.evaluate.tamp_instances import _instance_row, tamp_instances


def test_instances_start_after_align_with_the_gripper_at_the_object(tmp_path):
    instances = tamp_instances(2, n_objects=1, seed=0, budget_s=20.0, horizon=200, progress=False)
    assert len(instances) == 2
    assert np.all((instances.scripted_steps > 0) & (instances.scripted_steps <= 200))
    assert not np.allclose(instances.qpos[0], instances.qpos[1])
    model = instances.scene().model()
    data = mujoco.MjData(model)
    obj = model.joint(f"obj_{instances.object_index}_joint")
    for qpos, goal in zip(instances.qpos, instances.p_world_goal):
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        p_obj = qpos[obj.qposadr[0]:obj.qposadr[0] + 3]
        assert np.linalg.norm(data.site(EE_SITE).xpos[:2] - p_obj[:2]) < 0.15  # aligned beside the block
        assert instances.scene().region.contains_xy(goal[:2])
    loaded = load_instances(instances.save(tmp_path / "tamp.npz"))
    np.testing.assert_array_equal(loaded.scripted_actions, instances.scripted_actions)


def test_a_start_whose_block_fell_off_the_table_is_no_instance(monkeypatch):
    # An earlier push of a plan can send the block off the table. Which problems do that depends on the
    # CPU's floating point, so here the block is 1 m below the table top where the final push starts.
    from mjx_tamp.evaluate import tamp_instances as module

    measured = module._start_positions

    def fallen(scene, qpos, obj):
        p_world_ee, p_world_obj = measured(scene, qpos, obj)
        return p_world_ee, p_world_obj - np.array([0.0, 0.0, 1.0])

    monkeypatch.setattr(module, "_start_positions", fallen)
    assert _instance_row((1, 8, 30.0, 200)) == "off_table"
