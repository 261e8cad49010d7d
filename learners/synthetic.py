"""A synthetic goal-reaching push dataset in the exact robomimic layout of `learners.schema`.

Each demo pushes an object in a straight line on a table to a goal; the end effector follows behind
it. Actions are a deterministic function of observation and goal:

    a[0:3] = (g - q) / max(|g - q|_inf, step)         object velocity command (q' = q + step a[0:3])
    a[3:6] = clip((q - 0.06 u - p) / (4 step), -1, 1)  end-effector correction towards the contact point
    a[6]   = 0.2                                       constant gripper command

with p, q the end-effector and object positions [m], g the goal, u the unit push direction and
step = 5 mm. A demo ends when the object reaches the goal, so the goal equals the final object
position (as after goal relabeling). Push lengths (inf-norm) ~ U(0.14, 0.6875) m give ~83.3 steps
per demo: 1000 demos ~ 83k transitions, 10,000 ~ 833k (the paper's 83,342 and 825,770).
"""

from __future__ import annotations

import numpy as np

from learners.writer import write_episodes

STEP = 0.005           # object displacement per step [m]
CONTACT = 0.06         # end-effector distance behind the object [m]
TABLE_Z = 0.45         # object height in the base frame [m]
GRIPPER = 0.2          # constant gripper command
PUSH_RANGE = (0.14, 0.6875)  # inf-norm push length [m]


def write_synthetic(path: str, demos: int, seed: int = 0, valid_fraction: float = 0.1) -> int:
    """Write `demos` demonstrations to `path` (overwriting it); returns the number of transitions."""
    rng = np.random.default_rng(seed)
    episodes = [_episode(rng) for _ in range(demos)]
    env_args = {"env_name": "SyntheticPush", "env_type": 0, "env_kwargs": {"step": STEP, "seed": seed}}
    return write_episodes(path, episodes, env_args, valid_fraction, seed=int(rng.integers(2**31)))


def _episode(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """One push: per-step observations (T + 1 rows), actions and rewards (T rows)."""
    theta = rng.uniform(0.0, 2.0 * np.pi)
    direction = np.array([np.cos(theta), np.sin(theta), 0.0])
    direction /= np.abs(direction).max()
    q = np.array([rng.uniform(0.4, 0.8), rng.uniform(-0.3, 0.3), TABLE_Z])
    goal = q + rng.uniform(*PUSH_RANGE) * direction
    u = direction / np.linalg.norm(direction)
    p = q - CONTACT * u + rng.normal(0.0, 0.01, 3)
    yaw = rng.uniform(-np.pi, np.pi)
    eef_quat = np.array([0.0, np.cos(theta / 2), np.sin(theta / 2), 0.0])
    ps, qs, actions = [p], [q], []
    while np.abs(goal - q).max() > 1e-9:
        a = np.empty(7)
        a[0:3] = (goal - q) / max(np.abs(goal - q).max(), STEP)
        a[3:6] = np.clip((q - CONTACT * u - p) / (4 * STEP), -1.0, 1.0)
        a[6] = GRIPPER
        q = q + STEP * a[0:3]
        p = p + STEP * (a[0:3] + a[3:6])
        ps.append(p)
        qs.append(q)
        actions.append(a)
    ps, qs = np.array(ps), np.array(qs)
    t = np.arange(len(qs))
    yaws = yaw + 0.002 * t
    return {
        "eef_pos": ps,
        "eef_quat": np.tile(eef_quat, (len(qs), 1)),
        "object_pos": qs,
        "object_quat": np.stack([np.cos(yaws / 2), 0 * yaws, 0 * yaws, np.sin(yaws / 2)], axis=1),
        "goal_pos": np.tile(goal, (len(qs), 1)),
        "actions": np.array(actions),
        "rewards": 1.0 - np.tanh(10.0 * np.linalg.norm(goal - qs[1:], axis=1)),
        "states": np.concatenate([ps, qs, yaws[:, None]], axis=1),
    }
