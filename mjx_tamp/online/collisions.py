"""Which kinds of robot contact an MJX state has: the safety record of online training.

A contact is active when its distance is negative (penetration; the scene's contact margins are 0).
Robot geoms are all of TIAGo's collision geoms (gripper, wrist, forearm and base, models/robot.py).
Kinds, in the order of `KINDS`:
- arm_table: a robot geom touches the table,
- arm_pushed: a robot geom touches the pushed object (pushing itself makes these),
- arm_other: a robot geom touches any other object.
"""

from __future__ import annotations

import jax.numpy as jnp
import mujoco
import numpy as np

from models.robot import ARM_CONTACT_GEOMS, BASE_GEOM
from models.scene import Scene
from mjx_tamp.errors import SceneError

KINDS = ("arm_table", "arm_pushed", "arm_other")
TABLE_GEOM = "table_collision"


class ContactKinds:
    """contacts(state) -> (3,) bool: whether an MjxPushState has an active contact of each kind."""

    kinds = KINDS

    def __init__(self, scene: Scene, model: mujoco.MjModel, object_index: int = 0):
        def geom_mask(names):
            mask = np.zeros(model.ngeom, bool)
            for name in names:
                gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
                if gid < 0:
                    raise SceneError(f"model has no geom '{name}': build it with models.build_scene")
                mask[gid] = True
            return jnp.asarray(mask)

        objects = [f"{o.name}_geom" for o in scene.objects]
        self.robot = geom_mask((*ARM_CONTACT_GEOMS, BASE_GEOM))
        self.others = [geom_mask([TABLE_GEOM]), geom_mask([objects[object_index]]),
                       geom_mask(objects[:object_index] + objects[object_index + 1:])]

    def __call__(self, state) -> jnp.ndarray:
        contact = state.data._impl.contact
        g1, g2 = contact.geom1, contact.geom2
        active = contact.dist < 0
        robot1, robot2 = self.robot[g1], self.robot[g2]
        return jnp.stack([
            jnp.any(active & ((robot1 & other[g2]) | (robot2 & other[g1]))) for other in self.others
        ])
