"""A scripted push that records what the push environment would observe, at 20 Hz."""

from __future__ import annotations

import numpy as np

from planners.tiago.skills import ScriptedPush
from mjx_tamp.env.layout import PushLayout
from mjx_tamp.env.state import task_state


class RecordingPush(ScriptedPush):
    """ScriptedPush that keeps obs (14-D, base frame), the commanded actions and MuJoCo states.

    `act` is called before every control step, so obs[t] precedes actions[t]; the call that ends the
    push (returns None) records the last observation. States are (qpos, qvel) concatenated.
    """

    def __init__(self, table_top_z: float):
        self.table_top_z = table_top_z
        self.records: list[dict] = []

    def start(self, model, data, request) -> None:
        super().start(model, data, request)
        self.layout = PushLayout.from_model(model, request.obj, self.table_top_z)
        self.records.append({"request": request, "obs": [], "actions": [], "states": []})

    def act(self, model, data):
        rec = self.records[-1]
        goal = np.asarray(rec["request"].p_world_goal)
        state = task_state(np, self.layout, data.qpos, data.qvel, data.site_xpos, data.xquat, goal, None, 0, False)
        rec["obs"].append(state.obs)
        rec["states"].append(np.concatenate([data.qpos, data.qvel]))
        action = super().act(model, data)
        if action is not None:
            rec["actions"].append(np.clip(action, -1.0, 1.0))
        return action
