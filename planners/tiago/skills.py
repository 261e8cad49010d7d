"""The push as a replaceable skill.

A PushSkill is started with a PushRequest (the state after `align` and the goal) and then asked for
one action per 20 Hz control step: 7 numbers in [-1, 1], each arm joint's position target moving by
action * MAX_DQ_RAD (the push environment's action semantics, mjx_tamp/env/task.py). It returns None
when it is done. ScriptedPush replays the planned joint interpolation open loop; a learned policy
implements the same two methods.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from planners.geometry.push_motion import MAX_DQ_RAD, MAX_PUSH_STEPS


@dataclass(frozen=True)
class PushRequest:
    obj: str
    p_world_goal: np.ndarray  # (3,) the block's target centre [m]
    planned_targets: np.ndarray  # (N + 1, 7) the scripted push's arm joint targets [rad]
    max_steps: int = MAX_PUSH_STEPS


class PushSkill(Protocol):
    def start(self, model: mujoco.MjModel, data: mujoco.MjData, request: PushRequest) -> None: ...

    def act(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray | None: ...


def scripted_actions(request: PushRequest) -> np.ndarray:
    """(N, 7) the scripted push's actions: the planned joint target steps in action units, in [-1, 1]."""
    return np.clip(np.diff(request.planned_targets, axis=0) / MAX_DQ_RAD, -1.0, 1.0)


class ScriptedPush:
    """The paper's scripted push: the planned joint targets, one step per control step, open loop."""

    def start(self, model, data, request: PushRequest) -> None:
        self._actions = list(scripted_actions(request))

    def act(self, model, data) -> np.ndarray | None:
        return self._actions.pop(0) if self._actions else None
