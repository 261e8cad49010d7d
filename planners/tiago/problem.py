"""`build_problem(scene) -> Problem`: the TIAGo block task as a PDDLStream-style problem.

Objects: the blocks (by their scene names), `table`, `region` (the goal plate), their initial poses
`pinit<i>` and the start base configuration `q0`. Goal: every block On the region. Blocks that must
be pushed may also be pushed to an intermediate pose on the table: TIAGo reaches about 0.8 m from its
base centre and the base cannot go under the table, so a block far out on a long side cannot be
pushed into the central region in one push from anywhere.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from models.scene import Scene
from mjx_tamp.errors import PlanningError
from planners.geometry.samplers import resting_size
from planners.pddl import Atom, Literal, load_domain, load_streams
from planners.problem import Problem
from planners.tiago.streams import StreamConfig, TiagoStreams
from planners.tiago.values import ObjPose, WorldState
from planners.tiago.world import TiagoWorld

RESTING_TOL_M = 1e-3


def build_problem(scene: Scene, seed: int | Sequence[int] | None = None, config: StreamConfig = StreamConfig(),
                  state: WorldState | None = None) -> Problem:
    """The problem for `scene` from `state` (default: the scene's initial state); streams sample with
    `seed` (default: the scene's seed)."""
    world = TiagoWorld(scene)
    rng = np.random.default_rng(scene.config.seed if seed is None else seed)
    if state is None:
        state = WorldState(world.base_init, {o.name: ObjPose(o.name, np.array(o.p_world_init, float), o.yaw_init)
                                             for o in scene.objects})
    streams = TiagoStreams(world, rng, config, {name: pose.rest for name, pose in state.poses.items()})
    values = {"table": "table", "region": "region", "q0": state.base}
    init = [Atom("handempty", ()), Atom("canmove", ()), Atom("bconf", ("q0",)), Atom("atbconf", ("q0",))]
    goal = []
    for i, spec in enumerate(scene.objects):
        obj, pose_name = spec.name, f"pinit{i}"
        if obj not in state.poses:
            raise PlanningError(f"the state has no pose for {obj} (it has {sorted(state.poses)}): give every block of the scene")
        pose = state.poses[obj]
        size = resting_size(spec.size_m, pose.rest)
        _check_resting(scene, spec.name, size, pose)
        values[obj], values[pose_name] = obj, pose
        init += [
            Atom("graspable" if spec.graspable else "alignable", (obj,)),
            Atom("stackable", (obj, "region")),
            # A block that must be pushed may need a stop on the table on its way (see module doc).
            *([] if spec.graspable else [Atom("stackable", (obj, "table"))]),
            Atom("pose", (obj, pose_name)),
            Atom("atpose", (obj, pose_name)),
            Atom("supported", (obj, pose_name, "table")),
        ]
        if scene.region.contains_xy(pose.p_world[:2], size[:2]):
            init.append(Atom("supported", (obj, pose_name, "region")))
        goal.append(Literal(Atom("on", (obj, "region"))))
    return Problem(load_domain(), load_streams(), streams.functions(), values, tuple(init), tuple(goal), context=world)


def _check_resting(scene: Scene, name: str, size_m: np.ndarray, pose: ObjPose) -> None:
    table = scene.table
    z_resting = table.top_z + 0.5 * size_m[2]
    on_table = np.all(np.abs(pose.p_world[:2] - np.asarray(table.center_xy)) <= 0.5 * np.asarray(table.size_xy))
    if abs(pose.p_world[2] - z_resting) > RESTING_TOL_M or not on_table:
        raise PlanningError(
            f"{name} at {pose.p_world.tolist()} is not resting on the table (its centre should be at "
            f"z = {z_resting:.4f} m inside the table top): fix the scene or the state"
        )
