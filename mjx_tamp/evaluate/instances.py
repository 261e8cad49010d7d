"""Evaluation instances: push start states after `align`, goals, and the scripted push for each.

A set is saved as one `.npz` file so that every policy and baseline is evaluated on the same
instances. All instances of a set share one scene layout (object count, sizes, friction): only the
state differs, so MJX evaluates them with one model. The pushed object is `obj_<object_index>`.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models import SceneConfig, build_scene
from models.scene import Scene
from mjx_tamp.env.instance import PushInstance
from mjx_tamp.errors import MjxTampError

FORMAT = "mjx_tamp.eval_instances/1"
ARRAY_FIELDS = ("qpos", "ctrl", "p_world_goal", "scripted_actions", "scripted_steps")


@dataclass(frozen=True)
class EvalInstances:
    qpos: np.ndarray  # (N, nq)
    ctrl: np.ndarray  # (N, nu)
    p_world_goal: np.ndarray  # (N, 3) [m]
    scripted_actions: np.ndarray  # (N, T, 7) the scripted push's actions, zero-padded
    scripted_steps: np.ndarray  # (N,) how many of them are real
    scene_config: SceneConfig  # the layout; its seed is the one of the first instance
    object_index: int = 0
    source: str = ""  # how the instances were made (for the record)

    def __len__(self) -> int:
        return len(self.qpos)

    def scene(self) -> Scene:
        return build_scene(self.scene_config)

    def push_instances(self) -> PushInstance:
        """All instances as one batched PushInstance (leading axis N)."""
        return PushInstance(qpos=self.qpos, ctrl=self.ctrl, p_world_goal=self.p_world_goal)

    def take(self, n: int) -> "EvalInstances":
        return self._map(lambda x: x[:n])

    def tile(self, reps: int) -> "EvalInstances":
        """Every instance `reps` times over (for benchmarks at a given number of rollouts)."""
        return self._map(lambda x: np.concatenate([x] * reps))

    def _map(self, fn) -> "EvalInstances":
        return dataclasses.replace(self, **{k: fn(getattr(self, k)) for k in ARRAY_FIELDS})

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {"format": FORMAT, "scene_config": dataclasses.asdict(self.scene_config),
                "object_index": self.object_index, "source": self.source}
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(tmp, **{k: getattr(self, k) for k in ARRAY_FIELDS}, meta=np.array(json.dumps(meta)))
        tmp.replace(path)
        return path


def load_instances(path: str | Path) -> EvalInstances:
    path = Path(path)
    if not path.exists():
        raise MjxTampError(f"instance file {path} does not exist: make one with `mjx-tamp instances`")
    with np.load(path, allow_pickle=False) as f:
        try:
            meta = json.loads(str(f["meta"]))
            arrays = {k: f[k] for k in ARRAY_FIELDS}
        except KeyError as err:
            raise MjxTampError(f"{path} is not an instance file (missing {err}): make one with `mjx-tamp instances`")
    if meta.get("format") != FORMAT:
        raise MjxTampError(f"{path} has format {meta.get('format')!r}, expected {FORMAT!r}")
    config = meta["scene_config"]
    if config.get("init_xy_m") is not None:
        config["init_xy_m"] = tuple(tuple(p) for p in config["init_xy_m"])
    config = {k: tuple(v) if isinstance(v, list) else v for k, v in config.items()}
    instances = EvalInstances(**arrays, scene_config=SceneConfig(**config),
                              object_index=int(meta["object_index"]), source=meta.get("source", ""))
    _check(instances, path)
    return instances


def _check(inst: EvalInstances, path) -> None:
    n = len(inst.qpos)
    model = inst.scene().model()
    problems = []
    if n == 0:
        problems.append("it holds no instances")
    if inst.qpos.shape[1:] != (model.nq,) or inst.ctrl.shape[1:] != (model.nu,):
        problems.append(f"qpos/ctrl widths {inst.qpos.shape[1:]}/{inst.ctrl.shape[1:]} do not fit the scene (nq {model.nq}, nu {model.nu})")
    if inst.p_world_goal.shape != (n, 3) or inst.scripted_actions.shape[0] != n or inst.scripted_steps.shape != (n,):
        problems.append("array lengths disagree")
    for name in ("qpos", "ctrl", "p_world_goal", "scripted_actions"):
        if not np.all(np.isfinite(getattr(inst, name))):
            problems.append(f"{name} has non-finite entries")
    if problems:
        raise MjxTampError(f"instance file {path} is broken: " + "; ".join(problems))


def reference_instances(n: int, seed: int = 0, horizon: int = 200) -> EvalInstances:
    """Instances without a planner: the reference push start (mjx_tamp.env.reference) with the block
    placed at random within reach of the starting base, and a straight-line push as the scripted one.
    For tests and benchmarks; experiments use instances from TAMP-solved problems."""
    from mjx_tamp.env.reference import push_actions, reference_instance

    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n):
        xy = (rng.uniform(-0.42, -0.25), rng.uniform(-0.25, 0.25))
        config = SceneConfig(n_objects=1, seed=seed * 100_003 + i, init_xy_m=(xy,), random_yaw=False)
        scene = build_scene(config)
        start = reference_instance(scene)
        distance = np.linalg.norm(start.p_world_goal[:2] - np.asarray(xy))
        steps = min(horizon, int(np.ceil((distance + 0.03) / 0.004)))
        actions = np.zeros((horizon, 7))
        actions[:steps] = push_actions(scene, start, steps)
        rows.append((start, actions, steps))
    return EvalInstances(
        qpos=np.stack([r[0].qpos for r in rows]), ctrl=np.stack([r[0].ctrl for r in rows]),
        p_world_goal=np.stack([r[0].p_world_goal for r in rows]),
        scripted_actions=np.stack([r[1] for r in rows]), scripted_steps=np.array([r[2] for r in rows]),
        scene_config=SceneConfig(n_objects=1, seed=seed * 100_003, random_yaw=False),
        source=f"reference_instances(n={n}, seed={seed})",
    )
