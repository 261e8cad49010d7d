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

import json

import h5py
import numpy as np

STEP = 0.005           # object displacement per step [m]
CONTACT = 0.06         # end-effector distance behind the object [m]
TABLE_Z = 0.45         # object height in the base frame [m]
GRIPPER = 0.2          # constant gripper command
PUSH_RANGE = (0.14, 0.6875)  # inf-norm push length [m]


def write_synthetic(path: str, demos: int, seed: int = 0, valid_fraction: float = 0.1) -> int:
    """Write `demos` demonstrations to `path` (overwriting it); returns the number of transitions."""
    rng = np.random.default_rng(seed)
    episodes = [_episode(rng) for _ in range(demos)]
    names = [f"demo_{i}" for i in range(demos)]
    n_valid = max(1, round(valid_fraction * demos)) if demos > 1 else 0
    order = rng.permutation(demos)
    total = sum(len(e["actions"]) for e in episodes)
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        data.attrs["total"] = total
        data.attrs["env_args"] = json.dumps(
            {"env_name": "SyntheticPush", "env_type": 0, "env_kwargs": {"step": STEP, "seed": seed}})
        for name, ep in zip(names, episodes):
            _write_demo(data.create_group(name), ep)
        mask = f.create_group("mask")
        mask["train"] = np.array(sorted((names[i] for i in order[n_valid:]), key=_index), dtype="S")
        mask["valid"] = np.array(sorted((names[i] for i in order[:n_valid]), key=_index), dtype="S")
    return total


def _index(name: str) -> int:
    return int(name[5:])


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


def _write_demo(g: h5py.Group, ep: dict[str, np.ndarray]) -> None:
    n = len(ep["actions"])
    g.attrs["num_samples"] = n
    for key in ("eef_pos", "eef_quat", "object_pos", "object_quat", "goal_pos"):
        g[f"obs/{key}"] = ep[key][:n].astype(np.float32)
        g[f"next_obs/{key}"] = ep[key][1:].astype(np.float32)
    g["actions"] = ep["actions"].astype(np.float32)
    g["rewards"] = ep["rewards"].astype(np.float32)
    dones = np.zeros(n, np.int64)
    dones[-1] = 1
    g["dones"] = dones
    g["states"] = ep["states"][:n]
