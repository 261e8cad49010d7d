"""Training run configuration: a frozen dataclass with the paper's defaults, JSON round trip, overrides."""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from pathlib import Path
from typing import Any

from learners import registry
from learners.bc_rnn import BCRNNConfig
from learners.bcq import BCQConfig
from learners.dataset import DataConfig
from learners.errors import LearnerError


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One configuration trained for `seeds` seeds (seed i uses key fold_in(PRNGKey(seed), i))."""

    algo: BCRNNConfig | BCQConfig
    data: DataConfig
    seeds: int = 1
    seed: int = 0
    epochs: int = 2000
    steps_per_epoch: int = 100     # gradient steps per epoch (robomimic epoch_every_n_steps)
    valid_batches: int = 10        # validation minibatches per epoch (validation_epoch_every_n_steps)
    checkpoint_every: int = 50     # epochs; the last epoch is always saved
    max_checkpoints: int | None = None  # None keeps every checkpoint (they are evaluated later)

    def __post_init__(self):
        for name in ("seeds", "epochs", "steps_per_epoch", "valid_batches", "checkpoint_every"):
            if getattr(self, name) < 1:
                raise LearnerError(f"{name} must be at least 1, got {getattr(self, name)}")


def default_config(algo: str, data_path: str, **fields) -> TrainConfig:
    """The paper's configuration of `algo` ("bc-rnn" or "bcq") on `data_path`, with `fields` replaced."""
    return TrainConfig(algo=registry.config_class(algo)(), data=DataConfig(path=data_path), **fields)


def to_json(config: TrainConfig) -> dict[str, Any]:
    record = dataclasses.asdict(config)
    record["algo"] = {"name": config.algo.name, **record["algo"]}
    return record


def from_json(record: dict[str, Any]) -> TrainConfig:
    algo = dict(record["algo"])
    algo_cls = registry.config_class(algo.pop("name"))
    rest = {k: v for k, v in record.items() if k not in ("algo", "data")}
    return _build(TrainConfig, rest, algo=_build(algo_cls, algo), data=_build(DataConfig, record["data"]))


def save(config: TrainConfig, path: Path) -> None:
    Path(path).write_text(json.dumps(to_json(config), indent=2) + "\n")


def load(path: Path) -> TrainConfig:
    try:
        return from_json(json.loads(Path(path).read_text()))
    except (json.JSONDecodeError, KeyError, TypeError) as err:
        raise LearnerError(f"{path} is not a training configuration ({err})") from err


def with_overrides(config: TrainConfig, overrides: dict[str, str]) -> TrainConfig:
    """Replace fields by dotted name, values given as JSON text: {"algo.hidden_dim": "32"}."""
    try:
        return from_json(set_dotted(to_json(config), overrides, fixed=("name",)))
    except KeyError as err:
        raise LearnerError(f"no configuration field {err.args[0]!r}; see config.json of a run for names") from None


def set_dotted(record: dict[str, Any], overrides: dict[str, str], fixed: tuple[str, ...] = ()) -> dict[str, Any]:
    """`record` (nested dicts, changed in place) with fields set by dotted name from JSON text (text
    that is not JSON is kept as a string); KeyError(dotted name) for a field that does not exist or
    is one of `fixed`."""
    for dotted, text in overrides.items():
        *parents, leaf = dotted.split(".")
        node = record
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
        if not isinstance(node, dict) or leaf not in node or leaf in fixed:
            raise KeyError(dotted)
        try:
            node[leaf] = json.loads(text)
        except json.JSONDecodeError:
            node[leaf] = text
    return record


def _build(cls, values: dict[str, Any], **built):
    """`cls(**values, **built)`, with JSON `values` checked against the field types."""
    hints = typing.get_type_hints(cls)
    unknown = sorted(set(values) - {f.name for f in dataclasses.fields(cls)})
    if unknown:
        raise LearnerError(f"{cls.__name__} has no fields {unknown}")
    return cls(**{k: _coerce(f"{cls.__name__}.{k}", hints[k], v) for k, v in values.items()}, **built)


def _coerce(name: str, hint, value):
    """`value` (from JSON) as the type `hint` asks for; LearnerError when it cannot be."""
    if typing.get_origin(hint) is tuple and isinstance(value, (list, tuple)):
        return tuple(value)
    if hint is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(hint, types.UnionType):
        for arm in typing.get_args(hint):
            try:
                return _coerce(name, arm, value)
            except LearnerError:
                pass
    elif isinstance(value, typing.get_origin(hint) or hint) and not (hint is int and isinstance(value, bool)):
        return value
    raise LearnerError(f"{name} = {value!r} is not of type {hint}")
