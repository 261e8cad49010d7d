"""Online TQC + HER run configuration: a frozen dataclass, JSON round trip and `--set` overrides.

Defaults are the issue's: RL Zoo's FetchPush hyperparameters (learners.tqc, learners.her), 10,000
episodes of 100 steps (1M interactions) per seed, a checkpoint every 500 episodes.

Parallelism: each *round* runs one episode in each of `envs` environments per seed (all seeds in one
vmapped program); after every control step of the round, `updates_per_step` gradient steps follow, so
the update-to-data ratio is updates_per_step / envs (0.25 by default; RL Zoo's single environment
takes 1). Minibatches come from the episodes of earlier rounds only, because 'future' relabeling
needs whole episodes: learning starts after the first round (envs × horizon = 10,000 interactions per
seed, 1 % of the run), whose actions are uniform random (sb3's behaviour before `learning_starts`).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from learners.config import set_dotted
from learners.her import HERConfig
from learners.tqc import TQCConfig
from mjx_tamp.errors import MjxTampError


class OnlineConfigError(MjxTampError, ValueError):
    """An online training configuration that cannot run."""


@dataclasses.dataclass(frozen=True)
class OnlineConfig:
    instances: str                    # instance file of push starts and goals (mjx_tamp.evaluate.instances)
    tqc: TQCConfig = TQCConfig()
    her: HERConfig = HERConfig()
    seeds: int = 1
    seed: int = 0                     # seed i uses key fold_in(PRNGKey(seed), i)
    episodes: int = 10_000            # per seed
    envs: int = 100                   # parallel environments per seed
    horizon: int = 100                # control steps per episode (5 s at 20 Hz)
    updates_per_step: int = 25        # gradient steps per control step of all `envs`
    checkpoint_every: int = 500       # episodes per seed; the last round is always saved

    def __post_init__(self):
        for name in ("seeds", "episodes", "envs", "horizon", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise OnlineConfigError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.updates_per_step < 0:
            raise OnlineConfigError(f"updates_per_step must be at least 0, got {self.updates_per_step}")
        for name in ("episodes", "checkpoint_every"):
            if getattr(self, name) % self.envs:
                raise OnlineConfigError(f"{name} ({getattr(self, name)}) must be a multiple of envs "
                                        f"({self.envs}): every round runs one episode per environment")

    @property
    def rounds(self) -> int:
        return self.episodes // self.envs

    @property
    def update_to_data(self) -> float:
        """Gradient steps per environment interaction."""
        return self.updates_per_step / self.envs


def to_json(config: OnlineConfig) -> dict[str, Any]:
    return dataclasses.asdict(config)


def from_json(record: dict[str, Any]) -> OnlineConfig:
    try:
        rest = {k: v for k, v in record.items() if k not in ("tqc", "her")}
        return OnlineConfig(tqc=_build(TQCConfig, record.get("tqc", {})),
                            her=_build(HERConfig, record.get("her", {})), **rest)
    except TypeError as err:
        raise OnlineConfigError(f"not an online training configuration ({err})") from err


def save(config: OnlineConfig, path: Path) -> None:
    Path(path).write_text(json.dumps(to_json(config), indent=2) + "\n")


def load(path: Path) -> OnlineConfig:
    return from_json(json.loads(Path(path).read_text()))


def with_overrides(config: OnlineConfig, overrides: dict[str, str]) -> OnlineConfig:
    """Replace fields by dotted name, values as JSON text: {"tqc.hidden": "[64, 64]", "envs": "8"}."""
    try:
        return from_json(set_dotted(to_json(config), overrides))
    except KeyError as err:
        raise OnlineConfigError(f"no configuration field {err.args[0]!r}; see config.json of a run for names") from None


def _build(cls, values: dict[str, Any]):
    """`cls(**values)` with JSON lists turned back into tuples."""
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})
