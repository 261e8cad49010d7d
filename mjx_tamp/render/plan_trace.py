"""The trajectory of a solved TAMP plan run by the MuJoCo executor (every skill, every control step)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from models.scene import Scene
from planners.geometry.push_motion import CONTROL_HZ
from planners.plan import Plan
from planners.tiago.executor import ExecutionResult, Executor
from planners.tiago.skills import PushSkill, ScriptedPush
from mjx_tamp.render.trajectory import Trajectory


def trace_plan(scene: Scene, plan: Plan,
               push_skill: Callable[[], PushSkill] = ScriptedPush) -> tuple[Trajectory, ExecutionResult]:
    """Execute `plan` from the scene's initial state, keeping qpos after the reset and each control step."""
    qpos: list[np.ndarray] = []
    executor = Executor(scene, push_skill=push_skill, on_step=lambda model, data: qpos.append(data.qpos.copy()))
    result = executor.run(plan)
    return Trajectory(np.stack(qpos), 1.0 / CONTROL_HZ), result
