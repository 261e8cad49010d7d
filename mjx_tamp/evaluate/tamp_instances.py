"""Evaluation instances from TAMP-solved problems, as the paper makes them.

For each seeded problem: solve it (unsolved problems are excluded), execute the plan with the
scripted skills, and keep the state right after `align` before the final push into the region, the
push's goal and the scripted push's actions. Pushes longer than the horizon are excluded (the paper's
200-step limit), and so are starts where the block is off the table or the gripper is not beside it
(an earlier step of the open-loop plan left the block, or the base, away from where the plan expected
it).
"""

from __future__ import annotations

from contextlib import contextmanager
from multiprocessing import get_context

import mujoco
import numpy as np
from tqdm import tqdm

from models import EE_SITE, SceneConfig, build_scene
from mjx_tamp.env import task
from mjx_tamp.evaluate.instances import EvalInstances

SEED_STRIDE = 1_000_003  # problem k of set `seed` uses scene seed seed * SEED_STRIDE + k
ALIGNED_M = 0.12  # the ee site is at most this far (horizontally) from the block's centre after align


def tamp_instances(n: int, n_objects: int = 1, seed: int = 0, budget_s: float = 30.0, horizon: int = 200,
                   progress: bool = True, workers: int = 1) -> EvalInstances:
    """The first `n` usable problems of set `seed`, in problem order (the same set for any `workers`)."""
    rows, outcomes = [], []
    bar = tqdm(total=n, desc="instances", unit="inst", disable=not progress)
    with _pool(workers) as pool:
        tried = 0
        while len(rows) < n:
            batch = [(n_objects, seed * SEED_STRIDE + k, budget_s, horizon) for k in range(tried, tried + max(workers, 1) * 2)]
            tried += len(batch)
            for outcome in pool(batch):
                if len(rows) == n:
                    break
                outcomes.append(outcome)
                if isinstance(outcome, tuple):
                    rows.append(outcome)
                    bar.update(1)
            bar.set_postfix(solved=f"{sum(o != 'unsolved' for o in outcomes)}/{len(outcomes)}")
    bar.close()
    objects = {r[5] for r in rows}
    if len(objects) != 1:
        raise RuntimeError(f"pushes of different objects {sorted(objects)} in one instance set")
    reasons = ("unsolved", "too_long", "off_table", "misaligned")
    count = {reason: sum(o == reason for o in outcomes) for reason in reasons}
    return EvalInstances(
        qpos=np.stack([r[0] for r in rows]), ctrl=np.stack([r[1] for r in rows]),
        p_world_goal=np.stack([r[2] for r in rows]), scripted_actions=np.stack([r[3] for r in rows]),
        scripted_steps=np.array([r[4] for r in rows]),
        scene_config=SceneConfig(n_objects=n_objects, n_pushable=1, seed=seed * SEED_STRIDE),
        object_index=objects.pop(),
        source=f"tamp_instances(n={n}, objects={n_objects}, seed={seed}, budget={budget_s}): "
               f"{len(outcomes)} problems, {count['unsolved']} not solved, {count['too_long']} pushes over {horizon} steps, "
               f"{count['off_table']} blocks off the table, {count['misaligned']} misaligned starts",
    )


@contextmanager
def _pool(workers: int):
    """map(fn over problems) in problem order: in this process, or over `workers` processes."""
    if workers <= 1:
        yield lambda batch: map(_instance_row, batch)
        return
    with get_context("spawn").Pool(workers) as pool:
        yield lambda batch: pool.imap(_instance_row, batch)


def _instance_row(args) -> tuple | str:
    """One problem's instance row, or why it has none: 'unsolved', 'no_push', 'too_long', 'off_table',
    'misaligned'."""
    n_objects, scene_seed, budget_s, horizon = args
    from planners import build_problem, solve
    from planners.tiago.executor import Executor
    from planners.tiago.skills import ScriptedPush

    requests = []

    class RecordingPush(ScriptedPush):
        def start(self, model, data, request):
            requests.append(request)
            super().start(model, data, request)

    scene = build_scene(SceneConfig(n_objects=n_objects, n_pushable=1, seed=scene_seed))
    plan = solve(build_problem(scene), budget_s=budget_s)
    if not plan.solved:
        return "unsolved"
    result = Executor(scene, push_skill=RecordingPush).run(plan)
    final = [(p, r) for p, r in zip(result.pushes, requests) if p.goal_in_region]
    if not final:
        return "no_push"
    push, request = final[-1]
    actions = np.clip(np.diff(request.planned_targets, axis=0) / task.MAX_DQ_RAD, -1.0, 1.0)
    if len(actions) > horizon:
        return "too_long"
    p_world_ee, p_world_obj = _start_positions(scene, push.qpos_start, push.obj)
    if not scene.table.supports(p_world_obj):
        return "off_table"
    if np.linalg.norm(p_world_ee[:2] - p_world_obj[:2]) > ALIGNED_M:
        return "misaligned"
    padded = np.zeros((horizon, task.ACTION_DIM))
    padded[: len(actions)] = actions
    return (push.qpos_start, push.ctrl_start, push.p_world_goal, padded, len(actions), int(push.obj.split("_")[1]))


def _start_positions(scene, qpos: np.ndarray, obj: str) -> tuple[np.ndarray, np.ndarray]:
    """World positions [m] of the ee site and of block `obj` at `qpos`."""
    model = scene.model()
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    return data.site(EE_SITE).xpos.copy(), data.body(obj).xpos.copy()
