"""Contact kinds from MJX contact records: the robot against the table, the pushed and other objects."""

from __future__ import annotations

import types

import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.online.collisions import KINDS, ContactKinds


@pytest.fixture(scope="module")
def scene_model():
    scene = build_scene(SceneConfig(n_objects=2, seed=3))
    return scene, scene.model()


def _state(model, pairs):
    """A stand-in for MjxPushState with contacts (geom name 1, geom name 2, dist [m])."""
    gid = lambda name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    contact = types.SimpleNamespace(geom1=jnp.asarray([gid(a) for a, _, _ in pairs]),
                                    geom2=jnp.asarray([gid(b) for _, b, _ in pairs]),
                                    dist=jnp.asarray([d for _, _, d in pairs]))
    return types.SimpleNamespace(data=types.SimpleNamespace(_impl=types.SimpleNamespace(contact=contact)))


@pytest.mark.parametrize("pairs, expected", [
    ([("finger_left_collision", "table_collision", -1e-4)], (1, 0, 0)),
    ([("table_collision", "forearm_collision", -1e-4)], (1, 0, 0)),   # either order
    ([("palm_collision", "obj_0_geom", -2e-3)], (0, 1, 0)),
    ([("obj_1_geom", "wrist_collision", -1e-5)], (0, 0, 1)),
    ([("finger_left_collision", "table_collision", 1e-3),            # apart: not a contact
      ("obj_0_geom", "table_collision", -1e-4),                       # the block on the table
      ("obj_0_geom", "obj_1_geom", -1e-4)], (0, 0, 0)),               # blocks touching each other
])
def test_kinds(scene_model, pairs, expected):
    scene, model = scene_model
    kinds = ContactKinds(scene, model, object_index=0)
    assert kinds.kinds == KINDS == ("arm_table", "arm_pushed", "arm_other")
    np.testing.assert_array_equal(np.asarray(kinds(_state(model, pairs))), np.array(expected, bool))


def test_pushed_object_is_the_chosen_one(scene_model):
    scene, model = scene_model
    hit = _state(model, [("palm_collision", "obj_0_geom", -1e-3)])
    np.testing.assert_array_equal(np.asarray(ContactKinds(scene, model, object_index=1)(hit)), [False, False, True])
