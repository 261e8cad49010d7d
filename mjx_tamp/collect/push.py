"""The recorded push, independent of the simulator that runs it.

A `PushStart` is the state right after `align`, before a plan's final push into the region, with the
scripted push's actions; a backend runs it (MuJoCo C here, batches on MJX in mjx_push.py) from that
state at rest: the actions, then `SETTLE_STEPS` control steps holding the targets (as the executor
does before it measures a push), and returns a `PushRecord`. `part_fields` turns the two into the
fields of a part file: the outcome (within 5 cm of the goal and inside the region) and, through
`demo.finalize`, the dataset episode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.scene import Scene
from mjx_tamp.collect.demo import finalize
from mjx_tamp.env import task
from planners.tiago.executor import ExecutionConfig, PushOutcome

SETTLE_STEPS = ExecutionConfig().settle_steps  # control steps after the push, before measuring it


@dataclass(frozen=True)
class PushStart:
    obj: str  # the pushed block's name
    qpos: np.ndarray  # (nq,) after align
    ctrl: np.ndarray  # (nu,) servo targets holding it
    p_world_goal: np.ndarray  # (3,) [m]
    actions: np.ndarray  # (T, 7) the scripted push, in [-1, 1]


@dataclass(frozen=True)
class PushRecord:
    obs: np.ndarray  # (T + 1, 14) before the first and after each action (mjx_tamp.env.task)
    states: np.ndarray  # (T + 1, nq + nv) MuJoCo qpos and qvel at the same times
    p_world_final: np.ndarray  # (3,) the block's centre after settling [m]
    diverged: bool  # the physics diverged (env.state.physics_ok; the record stops there)


def run_push_mujoco(scene: Scene, start: PushStart) -> PushRecord:
    """Run the push on MuJoCo C (mjx_tamp.env.cpu.PushEnv)."""
    from mjx_tamp.env.cpu import PushEnv
    from mjx_tamp.env.instance import PushInstance

    env = PushEnv(scene, object_index=[o.name for o in scene.objects].index(start.obj))
    state = env.reset(PushInstance(start.qpos, start.ctrl, start.p_world_goal))
    obs, states = [state.obs], [np.concatenate([env.data.qpos, env.data.qvel])]
    hold = np.zeros((SETTLE_STEPS, task.ACTION_DIM))
    for t, action in enumerate(np.concatenate([start.actions, hold])):
        state = env.step(action)
        if state.failed:
            break
        if t < len(start.actions):
            obs.append(state.obs)
            states.append(np.concatenate([env.data.qpos, env.data.qvel]))
    o = env.layout.qpos_obj
    return PushRecord(np.array(obs), np.array(states), env.data.qpos[o:o + 3].copy(), bool(state.failed))


def part_fields(scene: Scene, start: PushStart, record: PushRecord) -> dict:
    """A part's fields for a recorded push: status ('demo', 'discarded' by demo.finalize, 'diverged',
    or 'off_table': the block ended off the table, pushed off by this push or by an earlier one of the
    plan), raw_steps, scripted_success, tamp_goal and the episode arrays as ep_<key>."""
    outcome = PushOutcome.measure(scene, start.obj, start.p_world_goal, record.p_world_final,
                                  start.qpos, start.ctrl, len(start.actions))
    fields = {"raw_steps": len(start.actions), "tamp_goal": start.p_world_goal,
              "scripted_success": outcome.success and not record.diverged}
    if record.diverged:
        return fields | {"status": "diverged"}
    if not scene.table.supports(record.p_world_final):
        return fields | {"status": "off_table"}
    episode = finalize(record.obs, start.actions, record.states)
    if episode is None:
        return fields | {"status": "discarded"}
    return fields | {"status": "demo"} | {f"ep_{key}": value for key, value in episode.items()}
