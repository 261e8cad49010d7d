"""Recorded pushes in batches on MJX: the `PushStart`s of many problems at once.

One jitted program (vmap over the batch, `lax.scan` over control steps) runs every push for
`MAX_PUSH_STEPS + SETTLE_STEPS` control steps, the scripted actions zero-padded (a zero action holds
the arm's targets, which is how the executor settles), and returns per-step observations, states and
failure flags; batches are padded to `batch` so the program compiles once. The same task code
(mjx_tamp.env) defines the observation on both backends.
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp
import numpy as np

from models.scene import Scene
from mjx_tamp.collect.push import SETTLE_STEPS, PushRecord, PushStart
from mjx_tamp.env import task
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.env.mjx_env import MjxPushEnv
from mjx_tamp.errors import MjxTampError
from planners.geometry.push_motion import MAX_PUSH_STEPS


class MjxPushRunner:
    """`run(starts) -> records` for pushes of block `obj` in scenes of `scene`'s layout (same object
    count, sizes and contact pairs; only the state differs between problems)."""

    def __init__(self, scene: Scene, obj: str, batch: int, horizon: int = MAX_PUSH_STEPS):
        if batch < 1:
            raise MjxTampError(f"the MJX batch must hold at least one push, got {batch}")
        names = [o.name for o in scene.objects]
        if obj not in names:
            raise MjxTampError(f"scene has no block {obj!r} (it has {names})")
        self.scene, self.obj, self.batch, self.horizon = scene, obj, batch, horizon
        self.env = MjxPushEnv(scene, object_index=names.index(obj))
        self.steps = horizon + SETTLE_STEPS
        self._program = jax.jit(jax.vmap(self._episode))
        self._compiled = None
        self.timing = {"compile_s": 0.0, "run_s": 0.0, "batches": 0}  # wall-clock seconds, program calls

    def _episode(self, qpos, ctrl, p_world_goal, actions):
        env = self.env
        state = env.reset(PushInstance(qpos, ctrl, p_world_goal))

        def step(state, action):
            state = env.step(state, action)
            return state, (state.task.obs, jnp.concatenate([state.data.qpos, state.data.qvel]), state.task.failed)

        _, (obs, states, failed) = jax.lax.scan(step, state, actions)
        first = jnp.concatenate([state.data.qpos, state.data.qvel])
        return jnp.concatenate([state.task.obs[None], obs]), jnp.concatenate([first[None], states]), failed

    def compile(self) -> None:
        """Compile the program for this batch size now (else on the first run)."""
        if self._compiled is None:
            start = time.perf_counter()
            m = self.env.model
            shapes = [(self.batch, m.nq), (self.batch, m.nu), (self.batch, 3), (self.batch, self.steps, task.ACTION_DIM)]
            self._compiled = self._program.lower(*(jax.ShapeDtypeStruct(s, jnp.float32) for s in shapes)).compile()
            self.timing["compile_s"] = time.perf_counter() - start

    def run(self, starts: list[PushStart]) -> list[PushRecord]:
        records = []
        for first in range(0, len(starts), self.batch):
            records += self._run_batch(starts[first:first + self.batch])
        return records

    def _run_batch(self, starts: list[PushStart]) -> list[PushRecord]:
        for s in starts:
            if s.obj != self.obj or len(s.actions) > self.horizon:
                raise MjxTampError(f"this runner pushes {self.obj} for at most {self.horizon} steps, "
                                   f"not {s.obj} for {len(s.actions)}")
        self.compile()
        padded = starts + [starts[-1]] * (self.batch - len(starts))
        actions = np.zeros((self.batch, self.steps, task.ACTION_DIM), np.float32)
        for i, s in enumerate(padded):
            actions[i, :len(s.actions)] = s.actions
        arrays = [np.stack([getattr(s, f) for s in padded]).astype(np.float32) for f in ("qpos", "ctrl", "p_world_goal")]
        start = time.perf_counter()
        obs, states, failed = jax.device_get(self._compiled(*arrays, actions))
        self.timing["run_s"] += time.perf_counter() - start
        self.timing["batches"] += 1
        o = self.env.layout.qpos_obj
        records = []
        for i, s in enumerate(starts):
            n = len(s.actions)
            end = n + SETTLE_STEPS
            records.append(PushRecord(obs[i, :n + 1].astype(np.float64), states[i, :n + 1].astype(np.float64),
                                      states[i, end, o:o + 3].astype(np.float64), bool(failed[i, :end].any())))
        return records
