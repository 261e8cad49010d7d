"""Python values behind the PDDL objects of the TIAGo domain. Arrays are in the world frame unless
the name says otherwise; arm configurations are the 7 arm joints [rad]."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from planners.geometry.frames import make_T, quat_of, rot_z


@dataclass(frozen=True, eq=False)
class ObjPose:
    """A block resting on a face: R_world_obj = rot_z(yaw) @ rest (frames.resting_frame); `rest` is
    the identity for a block standing upright, as every block starts."""

    obj: str
    p_world: np.ndarray  # block centre [m]
    yaw: float  # [rad]
    rest: np.ndarray = field(default_factory=lambda: np.eye(3))

    @property
    def R_world_obj(self) -> np.ndarray:
        return rot_z(self.yaw) @ self.rest

    @property
    def T_world_obj(self) -> np.ndarray:
        return make_T(self.p_world, self.R_world_obj)

    @cached_property
    def quat_world_obj(self) -> np.ndarray:
        """(w, x, y, z); kept, since collision queries set poses into a qpos many times over."""
        return quat_of(self.R_world_obj)


@dataclass(frozen=True, eq=False)
class Grasp:
    obj: str
    T_obj_ee: np.ndarray


@dataclass(frozen=True, eq=False)
class Alignment:
    """Where the gripper stands to push `obj` from `start` to `goal`."""

    obj: str
    start: ObjPose
    goal: ObjPose
    T_world_ee: np.ndarray


@dataclass(frozen=True, eq=False)
class BaseConf:
    x: float  # [m]
    y: float  # [m]
    yaw: float  # [rad]
    torso: float  # torso lift [m]

    @property
    def xy_yaw(self) -> np.ndarray:
        return np.array([self.x, self.y, self.yaw])


@dataclass(frozen=True, eq=False)
class WorldState:
    """Where a plan starts: the base and every block resting on the table, the arm at home, the
    hand empty."""

    base: BaseConf
    poses: Mapping[str, ObjPose]  # by block name


@dataclass(frozen=True, eq=False)
class Segment:
    """Arm joint path (N, 7) at a fixed base, fingers at `fingers_m`, carrying `held` (the block and
    T_ee_obj) or nothing. Rows from `contact_from` on are the straight last approach to a block."""

    path: np.ndarray
    fingers_m: float
    held: tuple[str, np.ndarray] | None = None
    contact_from: int | None = None
    lift_to: int | None = None  # a push's retreat: rows up to this one lift the gripper straight off the block


@dataclass(frozen=True, eq=False)
class ArmTraj:
    """An arm skill's motion at base `base`, `segments` in order.

    - "grasp": one segment home -> grasp configuration, with the block in hand (it serves pick and
      place: played forward, the hand closes or opens, played backward);
    - "align": one segment home -> above the block -> behind it;
    - "push": the scripted push (joint targets at 20 Hz, the block moving as if attached), then the
      retreat up and home.
    """

    kind: str
    obj: str
    base: BaseConf
    segments: tuple[Segment, ...]
    swept_xy: np.ndarray  # (2, 2): xy bounds [m] of the arm links along the motion
    push: Segment | None = None  # "align" only: the scripted push from the alignment, found with it

    @property
    def q_end(self) -> np.ndarray:
        return self.segments[-1].path[-1]


@dataclass(frozen=True, eq=False)
class BaseTraj:
    """Lift the torso to `torso_drive`, follow `path`, set the torso to the goal's."""

    path: np.ndarray  # (N, 3) x [m], y [m], yaw [rad]; turns in place and straight drives only
    start: BaseConf
    goal: BaseConf
    torso_drive: float  # [m]
