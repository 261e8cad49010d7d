"""The skill library: which push skill the TAMP executor runs.

`SkillLibrary(push="scripted")` is the paper's open-loop scripted push (planners.tiago.skills);
`SkillLibrary(push=RUN_DIR, epoch=E, seed_index=i)` runs seed i of a trained policy (BC-RNN, BCQ or
TQC checkpoint of `mjx-tamp train`) closed loop from the align state toward the planner's goal:
every 20 Hz control step it observes the 14-D push observation in the robot base frame, as the push
environment does, and commands the arm joints with the env's action semantics. It stops when the
object is within 5 cm of the goal (robomimic's terminate-on-success) or after the push's step limit.

    Executor(scene, push_skill=SkillLibrary(push="runs/bcq_1000", epoch=500).push_factory())
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import jax
import numpy as np

from mjx_tamp.env.layout import PushLayout
from mjx_tamp.env.state import task_state
from mjx_tamp.errors import MjxTampError
from planners.tiago.skills import PushRequest, PushSkill, ScriptedPush

SCRIPTED = "scripted"


@dataclass(frozen=True)
class SkillLibrary:
    """push: "scripted" or a training run folder; epoch: its checkpoint (default: the latest);
    seed_index: which of the run's seeds acts."""

    push: str = SCRIPTED
    epoch: int | None = None
    seed_index: int = 0
    sample_seed: int = 0  # seeds the policy's sampling (BCQ's action samples)

    def push_factory(self) -> Callable[[], PushSkill]:
        """A callable giving a fresh push skill per push (the executor's `push_skill` argument)."""
        if self.push == SCRIPTED:
            return ScriptedPush
        policy = LearnedPolicy.load(self.push, self.epoch, self.seed_index)
        key = jax.random.PRNGKey(self.sample_seed)
        counter = iter(range(1 << 62))
        return lambda: LearnedPush(policy, jax.random.fold_in(key, next(counter)))


@dataclass(frozen=True)
class LearnedPolicy:
    """One seed of a checkpoint with its `act` compiled once (shared by every push it runs)."""

    name: str
    epoch: int
    params: object
    act: Callable
    initial_carry: Callable

    @classmethod
    def load(cls, run_dir: str | Path, epoch: int | None = None, seed_index: int = 0) -> "LearnedPolicy":
        from mjx_tamp.evaluate.checkpoints import load_policy_checkpoint

        restored = load_policy_checkpoint(run_dir, epoch)
        params = restored.policy_params()
        seeds = jax.tree_util.tree_leaves(params)[0].shape[0]
        if not 0 <= seed_index < seeds:
            raise MjxTampError(f"{run_dir} has seeds 0..{seeds - 1}; seed index {seed_index} does not exist")
        one_seed = jax.tree_util.tree_map(lambda x: x[seed_index], params)
        learner = restored.learner
        return cls(learner.name, restored.epoch, one_seed, jax.jit(learner.act), learner.initial_carry)


class LearnedPush:
    """A PushSkill driven by a learned policy, closed loop on the executor's MuJoCo state."""

    def __init__(self, policy: LearnedPolicy, key):
        self.policy = policy
        self.key = key

    def start(self, model, data, request: PushRequest) -> None:
        # table_top_z only feeds the task's `fallen` flag, which the skill does not read
        self.layout = PushLayout.from_model(model, request.obj, table_top_z=0.0)
        self.p_world_goal = np.asarray(request.p_world_goal, dtype=np.float64)
        self.max_steps = request.max_steps
        self.carry = self.policy.initial_carry(())
        self.t = 0

    def act(self, model, data) -> np.ndarray | None:
        state = task_state(np, self.layout, data.qpos, data.qvel, data.site_xpos, data.xquat, self.p_world_goal,
                           None, self.t, False)
        if state.success or self.t >= self.max_steps:
            return None
        self.key, sub = jax.random.split(self.key)
        action, self.carry = self.policy.act(self.policy.params, np.float32(state.obs), np.float32(state.goal),
                                             self.carry, sub)
        self.t += 1
        return np.asarray(action, dtype=np.float64)
