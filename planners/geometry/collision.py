"""Collision checking in MuJoCo on an explicit set of geom pairs.

`planning_model(mjcf, pairs, margin_m)` compiles a copy of a scene whose only contacts are the given
geom pairs, reported by `mj_collision` when closer than `margin_m`; the qpos layout is the scene's.
Geoms without a name are named "<body>_geom<k>" (k: index within the body) first, so pairs can refer
to them. `CollisionChecker` runs kinematics + collision for a qpos and reports pairs that penetrate
deeper than a tolerance, or given pairs that come closer than a clearance; optionally restricted
to, or excluding, some geoms.
"""

from __future__ import annotations

from collections.abc import Iterable

import mujoco
import numpy as np

DEFAULT_TOLERANCE_M = 1e-3  # resting contact (block on table) is not a collision


def planning_model(mjcf: str, pairs: Iterable[tuple[str, str]], margin_m: float = 0.0) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_string(mjcf)
    for element in list(spec.pairs) + list(spec.excludes):
        spec.delete(element)
    for body in spec.bodies:
        for k, geom in enumerate(body.geoms):
            if not geom.name:
                geom.name = f"{body.name}_geom{k}"
            geom.contype = 0
            geom.conaffinity = 0
    for name1, name2 in pairs:
        spec.add_pair(geomname1=name1, geomname2=name2, condim=1, margin=margin_m, gap=0.0)
    return spec.compile()


class CollisionChecker:
    """Penetration queries on a planning model; owns one MjData."""

    def __init__(self, model: mujoco.MjModel, tolerance_m: float = DEFAULT_TOLERANCE_M):
        self.model = model
        self.data = mujoco.MjData(model)
        self.tolerance_m = tolerance_m

    def geom_id(self, name: str) -> int:
        return mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)

    def update(self, qpos: np.ndarray | None = None) -> None:
        """Kinematics for `qpos` (or the data's current qpos)."""
        if qpos is not None:
            self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)

    def penetrating_pairs(
        self,
        ignore: frozenset[int] = frozenset(),
        only: frozenset[int] | None = None,
        allowed: frozenset[tuple[int, int]] = frozenset(),
        keep_clear: frozenset[tuple[int, int]] = frozenset(),
        clearance_m: float = 0.0,
    ) -> list[tuple[int, int]]:
        """Geom pairs penetrating deeper than the tolerance at the current kinematics, or, for pairs
        in `keep_clear`, closer than `clearance_m` (at most the model's pair margin). Contacts with
        a geom in `ignore` or a pair in `allowed` are skipped; with `only`, just contacts involving a
        geom in `only` count. Pairs are ordered low id first."""
        mujoco.mj_collision(self.model, self.data)
        found = []
        if self.data.ncon == 0:
            return found
        contact = self.data.contact
        loosest = max(clearance_m, -self.tolerance_m) if keep_clear else -self.tolerance_m
        for k in np.flatnonzero(contact.dist < loosest):  # most contacts are only within the margin
            g1, g2 = sorted((int(contact.geom1[k]), int(contact.geom2[k])))
            limit = clearance_m if (g1, g2) in keep_clear else -self.tolerance_m
            if contact.dist[k] >= limit:
                continue
            if g1 in ignore or g2 in ignore or (g1, g2) in allowed:
                continue
            if only is not None and g1 not in only and g2 not in only:
                continue
            found.append((g1, g2))
        return found

    def in_collision(self, ignore=frozenset(), only=None, allowed=frozenset(), keep_clear=frozenset(), clearance_m=0.0) -> bool:
        return bool(self.penetrating_pairs(ignore, only, allowed, keep_clear, clearance_m))
