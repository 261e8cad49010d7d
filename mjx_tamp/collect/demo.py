"""From a recorded push to a dataset episode: discard, prune, relabel, reward.

- Discard pushes longer than `MAX_STEPS` (200) control steps, and pushes that never moved the block.
- Prune at the step the object stops moving: the last control step in which the object's centre moved
  more than `STILL_M` (1 mm, i.e. 2 cm/s at 20 Hz); later steps are dropped.
- Relabel the goal to the object's final position (after pruning).
- Dense reward r_t = -|p_obj(t+1) - goal| [m]; done = 1 at the last step.
"""

from __future__ import annotations

import numpy as np

MAX_STEPS = 200
STILL_M = 1e-3


def finalize(obs: np.ndarray, actions: np.ndarray, states: np.ndarray) -> dict[str, np.ndarray] | None:
    """obs (T+1, 14), actions (T, 7), states (T+1, D) → episode dict of learners.writer, or None."""
    if len(actions) == 0 or len(actions) > MAX_STEPS:
        return None
    moved = np.linalg.norm(np.diff(obs[:, 7:10], axis=0), axis=1) > STILL_M
    if not moved.any():
        return None
    t_end = int(np.flatnonzero(moved)[-1]) + 1  # steps kept
    obs, actions, states = obs[: t_end + 1], actions[:t_end], states[: t_end + 1]
    goal = obs[-1, 7:10]
    return {
        "eef_pos": obs[:, 0:3], "eef_quat": obs[:, 3:7], "object_pos": obs[:, 7:10], "object_quat": obs[:, 10:14],
        "goal_pos": np.tile(goal, (len(obs), 1)),
        "actions": actions,
        "rewards": -np.linalg.norm(obs[1:, 7:10] - goal, axis=1),
        "states": states,
    }
