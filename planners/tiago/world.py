"""TIAGo at the table as the planners see it: a collision model of the scene, kinematics and IK.

The scene's own contact pairs are for dynamics (gripper and forearm against blocks and table); the
planning model instead checks every arm link and the base against the table and the blocks, the
forearm, wrist and gripper against the robot body (base, column, torso, head boxes), and blocks against
the table and each other. Blocks that a query does not involve are parked below the floor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from models.robot import ARM_JOINTS, BASE_GEOM, BASE_JOINTS, EE_SITE, FINGER_JOINTS, GRIPPER_GEOMS, TORSO_JOINT
from models.scene import Scene
from planners.geometry.collision import CollisionChecker, planning_model
from planners.geometry.frames import make_T
from planners.geometry.ik import IkConfig, SiteIk
from planners.tiago.values import BaseConf, ObjPose

ARM_GEOMS = (
    "arm_1_collision", "arm_2_collision", "arm_3_collision", "forearm_collision", "wrist_collision",
    "arm_6_link_geom0", *GRIPPER_GEOMS,
)
BODY_GEOMS = ("base_collision", "base_link_geom1", "torso_lift_link_geom0", "head_link_geom0")
SELF_COLLIDING_ARM_GEOMS = ARM_GEOMS[3:]  # forearm and beyond can reach the body
TABLE_GEOM = "table_collision"
FINGERS_OPEN_M = 0.045
BASE_RADIUS_M = 0.27
BASE_LIMIT_M = 2.5
PARK_Z_M = -10.0  # parked blocks, spaced along x
PAIR_MARGIN_M = 0.03  # contacts are reported this far out, so queries can ask for clearance
BASE_SHORTCUT_BAND_M = 1e-4  # base_ok's planar shortcut stays this far inside the exact collision boundary


def planning_pairs(object_geoms: tuple[str, ...]) -> list[tuple[str, str]]:
    pairs = [(g, TABLE_GEOM) for g in ARM_GEOMS + ("base_collision",)]
    pairs += [(a, b) for a in SELF_COLLIDING_ARM_GEOMS for b in BODY_GEOMS]
    for i, obj in enumerate(object_geoms):
        pairs.append((obj, TABLE_GEOM))
        pairs += [(obj, g) for g in ARM_GEOMS + BODY_GEOMS]
        pairs += [(obj, other) for other in object_geoms[i + 1:]]
    return pairs


@dataclass(frozen=True)
class GripperGeometry:
    """Gripper extents along its approach axis (ee z) from the ee origin [m], read from the model."""

    tip_m: float  # farthest finger point ahead of the ee origin
    finger_back_m: float  # finger point farthest behind it (negative)
    palm_front_m: float  # palm point farthest ahead of it (negative: the palm is behind)
    finger_radius_m: float


def gripper_geometry(model: mujoco.MjModel, data: mujoco.MjData, ee_site: int) -> GripperGeometry:
    mujoco.mj_kinematics(model, data)
    R_ee, p_ee = data.site_xmat[ee_site].reshape(3, 3), data.site_xpos[ee_site]

    def z_range(names):
        zs, radius = [], 0.0
        for name in names:
            g = model.geom(name).id
            axis = data.geom_xmat[g].reshape(3, 3)[:, 2] * model.geom_size[g, 1]
            for end in (data.geom_xpos[g] + axis, data.geom_xpos[g] - axis):
                zs.append(float(R_ee[:, 2] @ (end - p_ee)))
            radius = float(model.geom_size[g, 0])
        return min(zs) - radius, max(zs) + radius, radius

    finger_lo, finger_hi, finger_r = z_range(GRIPPER_GEOMS[:2])
    _, palm_hi, _ = z_range(GRIPPER_GEOMS[2:])
    return GripperGeometry(finger_hi, finger_lo, palm_hi, finger_r)


class TiagoWorld:
    """Collision checks and IK for one scene. Not thread-safe (one MjData)."""

    def __init__(self, scene: Scene, ik_config: IkConfig = IkConfig()):
        self.scene = scene
        self.objects = {o.name: o for o in scene.objects}
        geom_names = tuple(f"{o.name}_geom" for o in scene.objects)
        self.model = planning_model(scene.mjcf, planning_pairs(geom_names), PAIR_MARGIN_M)
        self.checker = CollisionChecker(self.model)
        self.ik = SiteIk(self.model, EE_SITE, ik_config)
        m = self.model
        self.base_adr = np.array([m.joint(j).qposadr[0] for j in BASE_JOINTS])
        self.torso_adr = int(m.joint(TORSO_JOINT).qposadr[0])
        self.arm_adr = np.array([m.joint(j).qposadr[0] for j in ARM_JOINTS])
        self.finger_adr = np.array([m.joint(j).qposadr[0] for j in FINGER_JOINTS])
        self.arm_lower = m.jnt_range[[m.joint(j).id for j in ARM_JOINTS], 0].copy()
        self.arm_upper = m.jnt_range[[m.joint(j).id for j in ARM_JOINTS], 1].copy()
        self.torso_range = tuple(m.jnt_range[m.joint(TORSO_JOINT).id])
        self.obj_adr = {name: int(m.joint(f"{name}_joint").qposadr[0]) for name in self.objects}
        self.obj_geom = {name: self.checker.geom_id(f"{name}_geom") for name in self.objects}
        self.table_geom = self.checker.geom_id(TABLE_GEOM)
        self.gripper_geoms = frozenset(self.checker.geom_id(g) for g in GRIPPER_GEOMS)
        self.arm_geom_ids = tuple(self.checker.geom_id(g) for g in ARM_GEOMS)
        self.ee_site = m.site(EE_SITE).id
        home = m.key("init").qpos
        self.q_init = home.copy()
        self.home_arm = home[self.arm_adr].copy()
        self.base_init = BaseConf(float(home[self.base_adr[0]]), float(home[self.base_adr[1]]), float(home[self.base_adr[2]]), float(home[self.torso_adr]))
        self._q_parked = self.q_init.copy()  # every block parked
        for i, adr in enumerate(self.obj_adr.values()):
            self._q_parked[adr:adr + 7] = (3.0 + 0.5 * i, 0.0, PARK_Z_M, 1.0, 0.0, 0.0, 0.0)
        self._query_sets: dict[tuple, tuple] = {}  # robot_ok's geom sets per kind of query
        self.arm_ik_joints = ARM_JOINTS
        self.reach_ik_joints = ("base_yaw", TORSO_JOINT, *ARM_JOINTS)
        self.checker.data.qpos[:] = self.q_init
        self.gripper = gripper_geometry(m, self.checker.data, self.ee_site)
        self._base_cut_m = self._base_penetration_distance()

    # -- configurations ----------------------------------------------------------------------
    def qpos(self, base: BaseConf, arm: np.ndarray, fingers_m: float, objects: Mapping[str, ObjPose] = {}) -> np.ndarray:
        """Scene qpos with the robot at (base, arm, fingers) and blocks at `objects`, others parked."""
        q = self._q_parked.copy()
        q[self.base_adr] = (base.x, base.y, base.yaw)
        q[self.torso_adr] = base.torso
        q[self.arm_adr] = arm
        q[self.finger_adr] = fingers_m
        for name, pose in objects.items():
            adr = self.obj_adr[name]
            q[adr:adr + 3], q[adr + 3:adr + 7] = pose.p_world, pose.quat_world_obj
        return q

    def T_world_ee(self) -> np.ndarray:
        """The ee pose at the checker's current kinematics."""
        d = self.checker.data
        return make_T(d.site_xpos[self.ee_site].copy(), d.site_xmat[self.ee_site].reshape(3, 3).copy())

    def ee_pose_at(self, base: BaseConf, arm: np.ndarray) -> np.ndarray:
        self.checker.update(self.qpos(base, arm, FINGERS_OPEN_M))
        return self.T_world_ee()

    # -- collision queries -------------------------------------------------------------------
    def robot_ok(
        self,
        base: BaseConf,
        arm: np.ndarray,
        fingers_m: float,
        obstacles: Mapping[str, ObjPose] = {},
        held: tuple[str, np.ndarray] | None = None,
        only_obj: str | None = None,
        held_on_table: bool = False,
        clearance_m: float = 0.0,
    ) -> bool:
        """No penetration of the robot (and the block it holds) with the table, itself and the
        `obstacles` blocks, which it must also stay `clearance_m` away from. `held` = (block,
        T_ee_obj), which may sink into the table when `held_on_table` (a pushed block slides on it);
        with `only_obj`, only contacts with that block count."""
        return self.arm_checker(base, fingers_m, obstacles, held, only_obj, held_on_table, clearance_m)(arm)

    def arm_checker(
        self,
        base: BaseConf,
        fingers_m: float,
        obstacles: Mapping[str, ObjPose] = {},
        held: tuple[str, np.ndarray] | None = None,
        only_obj: str | None = None,
        held_on_table: bool = False,
        clearance_m: float = 0.0,
    ) -> Callable[[np.ndarray], bool]:
        """robot_ok(base, arm, ...) as a function of the arm configuration alone: everything else is
        prepared once (for motion planners and path checks, which ask thousands of times)."""
        checker, data = self.checker, self.checker.data
        q = self.qpos(base, self.home_arm, fingers_m, obstacles)
        key = (frozenset(obstacles), None if held is None else held[0], only_obj, held_on_table, clearance_m > 0)
        sets = self._query_sets.get(key)
        if sets is None:
            sets = self._query_sets[key] = self._geom_sets(*key)
        arm_adr = self.arm_adr

        def ok(arm: np.ndarray) -> bool:
            data.qpos[:] = q
            data.qpos[arm_adr] = arm
            checker.update()
            if held is not None:
                name, T_ee_obj = held
                T = self.T_world_ee() @ T_ee_obj
                adr = self.obj_adr[name]
                data.qpos[adr:adr + 3] = T[:3, 3]
                mujoco.mju_mat2Quat(data.qpos[adr + 3:adr + 7], T[:3, :3].ravel())
                checker.update()
            return not checker.in_collision(*sets, clearance_m)

        return ok

    def _geom_sets(self, obstacles: frozenset[str], held: str | None, only_obj: str | None, held_on_table: bool,
                   keep_clear: bool) -> tuple:
        """robot_ok's (ignore, only, allowed, keep_clear) geom sets for one kind of query."""
        allowed = frozenset()
        if held is not None:
            g = self.obj_geom[held]
            touching = self.gripper_geoms | ({self.table_geom} if held_on_table else set())
            allowed = frozenset(tuple(sorted((g, f))) for f in touching)
        ignore = frozenset(self.obj_geom[n] for n in self.objects if n not in obstacles and n != held)
        only = None
        if only_obj is not None:
            only = frozenset({self.obj_geom[only_obj]})
            ignore = ignore | {self.table_geom}
        clear = frozenset()
        if keep_clear:
            clear = frozenset(tuple(sorted((self.obj_geom[n], g))) for n in obstacles for g in self.arm_geom_ids)
        return ignore, only, allowed, clear

    def base_ok(self, xy_yaw: np.ndarray, torso: float) -> bool:
        """The base with the arm at home, against the table and itself. A base whose capsule certainly
        penetrates the table (planar distance, see _base_penetration_distance) is answered without a
        collision query: the same answer, several times faster."""
        if self._base_cut_m is not None and self.table_distance_xy(xy_yaw[0], xy_yaw[1]) < self._base_cut_m:
            return False
        return self.robot_ok(BaseConf(*xy_yaw, torso), self.home_arm, FINGERS_OPEN_M)

    def base_blocked_along(self, origin_xy: np.ndarray, u: np.ndarray, r_lo: float, r_hi: float) -> float:
        """The largest r in [r_lo, r_hi] (to 1e-9 m) such that every base centre origin_xy + s * u, s in
        [r_lo, r], certainly penetrates the table (base_ok answers False without a query); r_lo - 1
        when origin_xy + r_lo * u does not. The planar table distance is convex along the ray, so the
        bases it puts too close form one interval, found by bisection."""
        cut = self._base_cut_m

        def blocked(r: float) -> bool:
            xy = origin_xy + r * u
            return self.table_distance_xy(xy[0], xy[1]) < cut

        if cut is None or not blocked(r_lo):
            return r_lo - 1.0
        if blocked(r_hi):
            return r_hi
        lo, hi = r_lo, r_hi
        while hi - lo > 1e-9:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if blocked(mid) else (lo, mid)
        return lo

    def _base_penetration_distance(self) -> float | None:
        """Planar distance [m] of the base centre from the table below which the base capsule penetrates
        the table deeper than the checker's tolerance (less a safety band), or None when the base geom
        is not a vertical capsule within the table's height (then base_ok always queries)."""
        m, d = self.model, self.checker.data
        mujoco.mj_kinematics(m, d)
        g = self.checker.geom_id(BASE_GEOM)
        radius, half_length = m.geom_size[g, :2]
        z, axis_z = d.geom_xpos[g, 2], abs(d.geom_xmat[g, 8])
        vertical = m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE and axis_z > 1.0 - 1e-9
        if not vertical or z - half_length < 0.0 or z + half_length > self.scene.table.top_z:
            return None
        return float(radius - self.checker.tolerance_m - BASE_SHORTCUT_BAND_M)

    def poses_clear(self, a: ObjPose, b: ObjPose, clearance_m: float) -> bool:
        """Blocks at `a` and `b` are at least `clearance_m` apart."""
        self.checker.update(self.qpos(self.base_init, self.home_arm, FINGERS_OPEN_M, {a.obj: a, b.obj: b}))
        dist = mujoco.mj_geomDistance(
            self.model, self.checker.data, self.obj_geom[a.obj], self.obj_geom[b.obj], clearance_m, None
        )
        return dist >= clearance_m

    # -- table geometry ----------------------------------------------------------------------
    def table_distance_xy(self, x: float, y: float) -> float:
        """Planar distance [m] of the point (x, y) from the table's footprint (0 above it)."""
        table = self.scene.table
        dx = abs(x - table.center_xy[0]) - 0.5 * table.size_xy[0]
        dy = abs(y - table.center_xy[1]) - 0.5 * table.size_xy[1]
        return math.hypot(max(dx, 0.0), max(dy, 0.0))

    def base_clear_of_table(self, xy: np.ndarray, margin_m: float) -> bool:
        outside = self.table_distance_xy(xy[0], xy[1])
        return outside >= BASE_RADIUS_M + margin_m and bool(np.all(np.abs(xy) <= BASE_LIMIT_M - BASE_RADIUS_M))

    @property
    def support_z(self) -> float:
        return self.scene.table.top_z

