"""Inverse kinematics with mink: a site pose target over a chosen subset of joints.

Each step solves mink's differential-IK QP (frame task with Levenberg-Marquardt damping, posture task
toward a nominal configuration, mink's ConfigurationLimit bounds) over the free joints only: the other
joints are held exactly, which is the QP mink builds with a DofFreezingTask equality constraint, with
those variables eliminated (a 7-9 variable QP instead of one over every dof of the scene, and no
equality rows), solved with DAQP. The solve is a fixed number of steps at most, so its time is bounded.
"""

from __future__ import annotations

from dataclasses import dataclass

import daqp
import mink
import mujoco
import numpy as np

from mjx_tamp.errors import PlanningError
from planners.geometry.frames import rotation_angle

_UNBOUNDED = 1e30  # DAQP's infinity


@dataclass(frozen=True)
class IkConfig:
    max_iters: int = 80
    dt_s: float = 0.2  # integration step of the differential IK [s]
    position_tol_m: float = 2e-3
    rotation_tol_rad: float = 0.02
    orientation_cost: float = 0.5  # relative to the position cost 1 (per [rad] vs per [m])
    posture_cost: float = 1e-2
    damping: float = 1e-4  # Levenberg-Marquardt damping of the QP


@dataclass(frozen=True)
class _FreeDofs:
    """The free joints' dofs (= qpos addresses: hinge and slide joints) and their position limits."""

    dofs: np.ndarray
    qpos: np.ndarray
    lower: np.ndarray  # [rad] or [m]; -inf where unlimited
    upper: np.ndarray
    no_rows: np.ndarray  # (0, n): DAQP's general-constraint matrix (bounds only)


class SiteIk:
    """Differential IK for one site of `model` (any model, e.g. a mobile manipulator scene)."""

    def __init__(self, model: mujoco.MjModel, site: str, config: IkConfig = IkConfig()):
        self.model = model
        self.site = site
        self.site_id = model.site(site).id
        self.config = config
        self.configuration = mink.Configuration(model)
        self.frame_task = mink.FrameTask(
            site, "site", position_cost=1.0, orientation_cost=config.orientation_cost, lm_damping=1.0
        )
        self.limit = mink.ConfigurationLimit(model)
        self._free_cache: dict[tuple[str, ...], _FreeDofs] = {}

    def _free(self, free_joints: tuple[str, ...]) -> _FreeDofs:
        free = self._free_cache.get(free_joints)
        if free is None:
            joints = [self.model.joint(name) for name in free_joints]
            scalar = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
            if any(int(j.type[0]) not in scalar for j in joints):
                raise PlanningError(f"IK joints {free_joints} must be hinge or slide joints")
            qpos = np.array([int(j.qposadr[0]) for j in joints])
            lower = np.where(self.limit.lower[qpos] <= -mujoco.mjMAXVAL, -np.inf, self.limit.lower[qpos])
            upper = np.where(self.limit.upper[qpos] >= mujoco.mjMAXVAL, np.inf, self.limit.upper[qpos])
            free = _FreeDofs(np.array([int(j.dofadr[0]) for j in joints]), qpos, lower, upper, np.zeros((0, len(joints))))
            self._free_cache[free_joints] = free
        return free

    def solve(
        self,
        q_init: np.ndarray,
        T_world_target: np.ndarray,
        free_joints: tuple[str, ...],
        q_nominal: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """A qpos whose site pose matches `T_world_target` within tolerance, or None."""
        cfg = self.config
        free = self._free(tuple(free_joints))
        configuration = self.configuration
        configuration.update(np.array(q_init, dtype=float))
        qpos = configuration.data.qpos
        target = mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(T_world_target[:3, :3]), T_world_target[:3, 3]
        )
        self.frame_task.set_target(target)
        q_posture = np.asarray(q_init if q_nominal is None else q_nominal, dtype=float)[free.qpos]
        n = len(free.dofs)
        w = cfg.posture_cost
        gain = self.limit.gain
        for _ in range(cfg.max_iters):
            J_w, e_w, mu = self.frame_task.compute_qp_residual(configuration)
            J = J_w[:, free.dofs]
            q = qpos[free.qpos]
            H = J.T @ J
            H.flat[:: n + 1] += w * w + cfg.damping + mu
            c = -(e_w @ J) + w * w * (q - q_posture)
            upper = np.minimum(gain * (free.upper - q), _UNBOUNDED)
            lower = np.maximum(-gain * (q - free.lower), -_UNBOUNDED)
            dq, _, exitflag, _ = daqp.solve(H, c, free.no_rows, upper, lower)
            if exitflag <= 0:
                return None
            qpos[free.qpos] = q + dq
            configuration.update()
            if self._converged(T_world_target):
                return qpos.copy()
        return None

    def _converged(self, T_world_target: np.ndarray) -> bool:
        data = self.configuration.data
        p_err = np.linalg.norm(data.site_xpos[self.site_id] - T_world_target[:3, 3])
        if p_err > self.config.position_tol_m:
            return False
        R = data.site_xmat[self.site_id].reshape(3, 3)
        return rotation_angle(R, T_world_target[:3, :3]) <= self.config.rotation_tol_rad
