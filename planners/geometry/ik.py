"""Inverse kinematics with mink: a site pose target over a chosen subset of joints.

Joints outside `free_joints` are held exactly (mink DofFreezingTask as an equality constraint); a
posture task pulls the free joints toward a nominal configuration (regularisation); joint limits are
mink's ConfigurationLimit. The solve is a fixed number of differential-IK steps at most, so its time
is bounded.
"""

from __future__ import annotations

from dataclasses import dataclass

import mink
import mujoco
import numpy as np

from planners.geometry.frames import rotation_angle


@dataclass(frozen=True)
class IkConfig:
    max_iters: int = 80
    dt_s: float = 0.2  # integration step of the differential IK [s]
    position_tol_m: float = 2e-3
    rotation_tol_rad: float = 0.02
    orientation_cost: float = 0.5  # relative to the position cost 1 (per [rad] vs per [m])
    posture_cost: float = 1e-2
    damping: float = 1e-4  # Levenberg-Marquardt damping of the QP


class SiteIk:
    """Differential IK for one site of `model` (any model, e.g. a mobile manipulator scene)."""

    def __init__(self, model: mujoco.MjModel, site: str, config: IkConfig = IkConfig()):
        self.model = model
        self.site = site
        self.config = config
        self.configuration = mink.Configuration(model)
        self.frame_task = mink.FrameTask(
            site, "site", position_cost=1.0, orientation_cost=config.orientation_cost, lm_damping=1.0
        )
        self.posture_task = mink.PostureTask(model, cost=config.posture_cost)
        self.limits = [mink.ConfigurationLimit(model)]
        self._freeze_cache: dict[tuple[str, ...], mink.DofFreezingTask] = {}

    def _freeze(self, free_joints: tuple[str, ...]) -> mink.DofFreezingTask:
        task = self._freeze_cache.get(free_joints)
        if task is None:
            free_dofs = set()
            for name in free_joints:
                joint = self.model.joint(name)
                width = {0: 6, 1: 3, 2: 1, 3: 1}[int(joint.type[0])]
                free_dofs.update(range(int(joint.dofadr[0]), int(joint.dofadr[0]) + width))
            frozen = [i for i in range(self.model.nv) if i not in free_dofs]
            task = mink.DofFreezingTask(self.model, dof_indices=frozen)
            self._freeze_cache[free_joints] = task
        return task

    def solve(
        self,
        q_init: np.ndarray,
        T_world_target: np.ndarray,
        free_joints: tuple[str, ...],
        q_nominal: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """A qpos whose site pose matches `T_world_target` within tolerance, or None."""
        cfg = self.config
        self.configuration.update(np.array(q_init, dtype=float))
        target = mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(T_world_target[:3, :3]), T_world_target[:3, 3]
        )
        self.frame_task.set_target(target)
        self.posture_task.set_target(q_init if q_nominal is None else q_nominal)
        freeze = [self._freeze(tuple(free_joints))]
        tasks = [self.frame_task, self.posture_task]
        for _ in range(cfg.max_iters):
            velocity = mink.solve_ik(
                self.configuration, tasks, cfg.dt_s, "daqp", damping=cfg.damping, limits=self.limits, constraints=freeze
            )
            self.configuration.integrate_inplace(velocity, cfg.dt_s)
            if self._converged(T_world_target):
                return self.configuration.q.copy()
        return None

    def _converged(self, T_world_target: np.ndarray) -> bool:
        data = self.configuration.data
        site = self.model.site(self.site).id
        p_err = np.linalg.norm(data.site_xpos[site] - T_world_target[:3, 3])
        if p_err > self.config.position_tol_m:
            return False
        R = data.site_xmat[site].reshape(3, 3)
        return rotation_angle(R, T_world_target[:3, :3]) <= self.config.rotation_tol_rad
