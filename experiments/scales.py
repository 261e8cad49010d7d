"""Experiment scales: `paper` (the paper's sizes, for the GPU machine), `smoke` (end to end on a CPU
in minutes; CI runs it) and `quickstart` (the README's main job).

Every field is part of a run's identity: stages resume from what an earlier call with the same scale
left in the output folder and never redo finished work.
"""

from __future__ import annotations

import dataclasses
import json
import os
from typing import Any

# Small networks and short epochs for CPU scales (names: a run's config.json).
TINY_LEARNERS = {
    "bc-rnn": {"algo.hidden_dim": "32", "algo.batch_size": "32"},
    "bcq": {"algo.critic_layers": "[32, 32]", "algo.vae_layers": "[32, 32]", "algo.actor_layers": "[32, 32]",
            "algo.batch_size": "32", "algo.num_action_samples_act": "20"},
}
TINY_TQC = {"envs": "4", "horizon": "20", "updates_per_step": "2", "tqc.hidden": "[32, 32]",
            "tqc.batch_size": "64", "her.buffer_size": "4000"}


@dataclasses.dataclass(frozen=True)
class Scale:
    name: str
    demo_sizes: tuple[int, ...]            # Experiment 1's datasets (IL/ORL 100, 1k, 10k)
    seeds: int                             # offline learners, every configuration
    epochs: int
    checkpoint_every: int                  # epochs
    steps_per_epoch: int
    instances: int                         # evaluation instances per object count
    objects: tuple[int, ...]               # Experiment 3's object counts (one block not graspable)
    exp3_demos: int                        # IL/ORL trained on this many demos run in Experiment 3
    tqc_seeds: int
    tqc_episodes: int                      # per seed (100 steps each at paper scale)
    tqc_checkpoint_every: int              # episodes
    whole_task_problems: int               # TAMP problems executed per object count and push skill
    whole_task_seeds: int                  # seeds of each learned policy run on those problems
    learner_overrides: dict[str, dict[str, str]] = dataclasses.field(default_factory=dict)
    tqc_overrides: dict[str, str] = dataclasses.field(default_factory=dict)
    budget_s: float = 30.0                 # TAMP budget per problem
    collect_seed: int = 0                  # problems of demonstrations ...
    instance_seed: int = 1                 # ... and of evaluation: disjoint scene seeds
    bootstrap: int = 2000                  # resamples for the 90 % confidence intervals
    whole_task_replans: int = 3            # whole tasks run once more, solving again after off-plan pushes (0: not)

    def to_json(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


PAPER = Scale(name="paper", demo_sizes=(100, 1000, 10_000), seeds=20, epochs=2000, checkpoint_every=50,
              steps_per_epoch=100, instances=100, objects=(1, 2, 3), exp3_demos=1000, tqc_seeds=3,
              tqc_episodes=10_000, tqc_checkpoint_every=500, whole_task_problems=100, whole_task_seeds=3)

SMOKE = Scale(name="smoke", demo_sizes=(6, 12, 24), seeds=2, epochs=4, checkpoint_every=2, steps_per_epoch=10,
              instances=4, objects=(1, 2, 3), exp3_demos=12, tqc_seeds=2, tqc_episodes=8, tqc_checkpoint_every=4,
              whole_task_problems=2, whole_task_seeds=1, learner_overrides=TINY_LEARNERS, tqc_overrides=TINY_TQC)

QUICKSTART = Scale(name="quickstart", demo_sizes=(40,), seeds=2, epochs=40, checkpoint_every=10,
                   steps_per_epoch=50, instances=10, objects=(1,), exp3_demos=40, tqc_seeds=1, tqc_episodes=4,
                   tqc_checkpoint_every=4, whole_task_problems=2, whole_task_seeds=1,
                   learner_overrides=TINY_LEARNERS, tqc_overrides=TINY_TQC)

SCALES = {s.name: s for s in (PAPER, SMOKE, QUICKSTART)}


def with_overrides(scale: Scale, overrides: dict[str, str]) -> Scale:
    """`scale` with fields replaced, values as JSON text: {"epochs": "500", "demo_sizes": "[100, 1000]"}."""
    from mjx_tamp.errors import MjxTampError

    fields = {f.name: f for f in dataclasses.fields(Scale)}
    changes = {}
    for name, text in overrides.items():
        if name not in fields or name == "name":
            raise MjxTampError(f"no scale field {name!r}; fields: {', '.join(sorted(set(fields) - {'name'}))}")
        try:
            value = json.loads(text)
        except json.JSONDecodeError as err:
            raise MjxTampError(f"scale field {name}: {text!r} is not JSON ({err})") from err
        default = getattr(scale, name)
        if isinstance(default, tuple):
            value = tuple(value) if isinstance(value, list) else (value,)
        elif isinstance(default, float) and isinstance(value, int):
            value = float(value)
        if type(value) is not type(default):
            raise MjxTampError(f"scale field {name} takes a {type(default).__name__}, got {text!r}")
        changes[name] = value
    return dataclasses.replace(scale, **changes)


def collect_workers() -> int:
    """Collection processes: one per core this process may run on (TAMP and the MuJoCo C executor are
    single-threaded; `taskset` narrows them)."""
    return max(1, len(os.sched_getaffinity(0)))
