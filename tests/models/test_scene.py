import mujoco
import numpy as np
import pytest
from mujoco import mjx

from models import SceneConfig, build_scene
from models.placement import footprint_radius
from mjx_tamp.errors import SceneError


@pytest.mark.parametrize("n_objects", [1, 2, 3, 4, 5])
def test_scene_loads_in_mujoco_and_mjx_and_settles(n_objects):
    scene = build_scene(SceneConfig(n_objects=n_objects, n_pushable=1, seed=n_objects))
    model = scene.model()
    assert model.nq == 13 + 7 * n_objects and model.nv == 13 + 6 * n_objects
    mjx.put_model(model)  # raises for geom pairs MJX (impl jax) cannot collide
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("init").id)
    mujoco.mj_step(model, data, nstep=200)
    assert np.all(np.isfinite(data.qpos))
    for obj in scene.objects:
        p = data.body(obj.name).xpos
        np.testing.assert_allclose(p, obj.p_world_init, atol=2e-3)  # blocks rest where they were placed


def test_contact_pairs_cover_the_task():
    scene = build_scene(SceneConfig(n_objects=2, n_pushable=1))
    model = scene.model()
    names = {
        frozenset((model.geom(model.pair_geom1[i]).name, model.geom(model.pair_geom2[i]).name))
        for i in range(model.npair)
    }
    assert frozenset(("obj_0_geom", "table_collision")) in names
    assert frozenset(("obj_0_geom", "obj_1_geom")) in names
    assert frozenset(("finger_left_collision", "obj_1_geom")) in names
    assert frozenset(("base_collision", "table_collision")) in names
    assert model.npair == 17
    types = {int(model.geom_type[g]) for g in range(model.ngeom) if model.geom_contype[g] or model.geom_conaffinity[g]}
    assert types == set()  # no implicit contacts: only explicit pairs


def test_placements_are_seeded_separated_and_goals_in_region():
    a = build_scene(SceneConfig(n_objects=4, n_pushable=2, seed=7))
    b = build_scene(SceneConfig(n_objects=4, n_pushable=2, seed=7))
    c = build_scene(SceneConfig(n_objects=4, n_pushable=2, seed=8))
    assert a.mjcf == b.mjcf and a.objects == b.objects
    assert a.objects != c.objects
    assert [o.graspable for o in a.objects] == [False, False, True, True]
    r = footprint_radius(a.config.block_size_m)
    xy = np.array([o.p_world_init[:2] for o in a.objects])
    for i in range(4):
        assert not a.region.contains_xy(xy[i])
        assert a.region.contains_xy(a.objects[i].p_world_goal[:2], a.config.block_size_m[:2])
        for j in range(i + 1, 4):
            assert np.linalg.norm(xy[i] - xy[j]) - 2 * r >= a.config.min_gap_m - 1e-9


@pytest.mark.parametrize(
    "config, message",
    [
        (SceneConfig(n_objects=0), "n_objects"),
        (SceneConfig(n_objects=6), "n_objects"),
        (SceneConfig(n_objects=2, n_pushable=3), "n_pushable"),
        (SceneConfig(block_size_m=(0.07, -0.07, 0.1)), "block_size_m"),
        (SceneConfig(n_objects=2, init_xy_m=((0.3, 0.3), (0.32, 0.3))), "apart"),
        (SceneConfig(n_objects=1, init_xy_m=((3.0, 0.0),)), "not on the table"),
        (SceneConfig(n_objects=5, region_size_xy_m=(0.1, 0.1)), "goal region"),
        (SceneConfig(solver_iterations=0), "solver_iterations"),
    ],
)
def test_impossible_requests_raise_clear_errors(config, message):
    with pytest.raises(SceneError, match=message):
        build_scene(config)


def test_solver_iterations_override_the_models_and_change_nothing_else():
    default, more = build_scene(SceneConfig()).model(), build_scene(SceneConfig(solver_iterations=20)).model()
    assert (default.opt.iterations, more.opt.iterations) == (10, 20)
    assert more.opt.ls_iterations == default.opt.ls_iterations and more.nq == default.nq


def test_the_table_supports_blocks_above_its_top_and_inside_its_footprint():
    scene = build_scene(SceneConfig(seed=0))
    table, block = scene.table, scene.objects[0]
    assert table.supports(block.p_world_init) and table.supports(block.p_world_goal)
    x_edge = table.center_xy[0] + 0.5 * table.size_xy[0]
    assert not table.supports((x_edge + 0.01, table.center_xy[1], table.top_z + 0.05))  # beyond the edge
    assert not table.supports((table.center_xy[0], table.center_xy[1], table.top_z - 0.01))  # fallen through
