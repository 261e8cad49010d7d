"""Scene builder: TIAGo, a table, blocks and the goal region, as one MJCF (via MjSpec).

`build_scene(SceneConfig(...)) -> Scene`. A Scene is frozen and cheap to pass around: it holds the
MJCF text and what the planners need to know (object specs, table, region); `scene.model()` compiles it.
Defaults follow the paper's "packed" problem (facts.md §A).
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from models import placement
from models.robot import ARM_CONTACT_GEOMS, BASE_GEOM, GRIPPER_GEOMS, HOME_KEY, ROBOT_XML
from mjx_tamp.errors import SceneError

MAX_OBJECTS = 5
ROBOT_TABLE_CONDIM = 1  # frictionless robot-table contact: blocks the arm, costs one constraint row


@dataclass(frozen=True)
class SceneConfig:
    """What scene to build. Lengths in [m], masses in [kg], angles in [rad]."""

    n_objects: int = 1
    n_pushable: int = 1  # the first n_pushable objects are not graspable (Alignable): they must be pushed
    seed: int = 0
    block_size_m: tuple[float, float, float] = (0.07, 0.07, 0.10)
    block_mass_kg: float = 0.05
    table_center_xy_m: tuple[float, float] = (0.0, 0.0)
    table_size_xy_m: tuple[float, float] = (1.0, 1.5)
    table_top_z_m: float = 0.6265
    region_size_xy_m: tuple[float, float] = (0.27, 0.27)  # goal plate at the table centre
    min_gap_m: float = 0.05  # between initial placements (edge to edge) and from the region
    goal_gap_m: float = 0.005  # between goal placements inside the region
    edge_margin_m: float = 0.08  # initial placements keep this far from the table edge
    base_start: tuple[float, float, float] = (-1.0, 0.0, 0.0)  # (x [m], y [m], yaw [rad])
    init_xy_m: tuple[tuple[float, float], ...] | None = None  # fixed initial centres instead of sampling
    random_yaw: bool = True
    friction_block_table: float = 0.5
    friction_block_gripper: float = 0.5
    friction_block_block: float = 0.5
    solver_iterations: int | None = None  # Newton iterations per physics step; None keeps the model's (10)

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self))


@dataclass(frozen=True)
class TableSpec:
    center_xy: tuple[float, float]
    size_xy: tuple[float, float]
    top_z: float

    def supports(self, p_world) -> bool:
        """True when a block centre at `p_world` [m] is above the top and over the table (the scene has
        no floor for blocks: one pushed off the edge falls for ever)."""
        return bool(p_world[2] >= self.top_z and _inside_xy(self.center_xy, self.size_xy, p_world[:2]))


@dataclass(frozen=True)
class RegionSpec:
    center_xy: tuple[float, float]
    size_xy: tuple[float, float]

    def contains_xy(self, p_xy, size_xy=(0.0, 0.0)) -> bool:
        """True when a footprint of `size_xy` centred at `p_xy` lies wholly inside the region."""
        return _inside_xy(self.center_xy, np.asarray(self.size_xy) - np.asarray(size_xy), p_xy)


def _inside_xy(center_xy, size_xy, p_xy) -> bool:
    """True when `p_xy` lies in the rectangle of `size_xy` centred at `center_xy` (edges included)."""
    return bool(np.all(np.abs(np.asarray(p_xy) - np.asarray(center_xy)) <= 0.5 * np.asarray(size_xy)))


@dataclass(frozen=True)
class ObjectSpec:
    name: str  # body "obj_<i>", free joint "obj_<i>_joint", geom "obj_<i>_geom"
    graspable: bool
    size_m: tuple[float, float, float]
    mass_kg: float
    p_world_init: tuple[float, float, float]  # centre [m]
    yaw_init: float  # [rad]
    p_world_goal: tuple[float, float, float]  # a sampled placement inside the region [m]


@dataclass(frozen=True)
class Scene:
    config: SceneConfig
    mjcf: str
    objects: tuple[ObjectSpec, ...]
    table: TableSpec
    region: RegionSpec

    def model(self) -> mujoco.MjModel:
        return mujoco.MjModel.from_xml_string(self.mjcf)

    @cached_property
    def contact_pairs(self) -> int:
        return self.model().npair

    def summary(self) -> dict:
        m = self.model()
        return {
            "n_objects": len(self.objects),
            "n_pushable": sum(not o.graspable for o in self.objects),
            "nq": m.nq,
            "nv": m.nv,
            "nu": m.nu,
            "ngeom": m.ngeom,
            "contact_pairs": m.npair,
            "timestep_s": m.opt.timestep,
            "objects": [dataclasses.asdict(o) for o in self.objects],
        }


def build_scene(config: SceneConfig = SceneConfig()) -> Scene:
    """Build the scene MJCF for `config`; raise SceneError for impossible requests."""
    _validate(config)
    rng = np.random.default_rng(config.seed)
    size = np.asarray(config.block_size_m, dtype=float)
    n = config.n_objects
    table = TableSpec(tuple(config.table_center_xy_m), tuple(config.table_size_xy_m), config.table_top_z_m)
    region = RegionSpec(tuple(config.table_center_xy_m), tuple(config.region_size_xy_m))

    radii = np.full(n, placement.footprint_radius(size))
    if config.init_xy_m is None:
        init_xy = placement.sample_initial_xy(
            rng, radii, table.center_xy, table.size_xy, config.edge_margin_m,
            region.center_xy, region.size_xy, config.min_gap_m,
        )
    else:
        init_xy = np.asarray(config.init_xy_m, dtype=float).reshape(n, 2)
        placement.check_initial_placements(init_xy, radii, config.min_gap_m)
        for i, p in enumerate(init_xy):
            if not placement.rect_distance(p, table.center_xy, np.asarray(table.size_xy) - 2 * radii[i]) == 0:
                raise SceneError(f"fixed initial position {p.tolist()} of object {i} is not on the table")
    yaws = rng.uniform(-np.pi, np.pi, n) if config.random_yaw else np.zeros(n)
    goal_xy = placement.sample_region_xy(rng, np.tile(size, (n, 1)), region.center_xy, region.size_xy, config.goal_gap_m)

    z = config.table_top_z_m + 0.5 * size[2]
    objects = tuple(
        ObjectSpec(
            name=f"obj_{i}",
            graspable=i >= config.n_pushable,
            size_m=tuple(size.tolist()),
            mass_kg=config.block_mass_kg,
            p_world_init=(float(init_xy[i, 0]), float(init_xy[i, 1]), float(z)),
            yaw_init=float(yaws[i]),
            p_world_goal=(float(goal_xy[i, 0]), float(goal_xy[i, 1]), float(z)),
        )
        for i in range(n)
    )
    spec = _make_spec(config, table, region, objects)
    return Scene(config=config, mjcf=spec.to_xml(), objects=objects, table=table, region=region)


def _validate(config: SceneConfig) -> None:
    if not 1 <= config.n_objects <= MAX_OBJECTS:
        raise SceneError(f"n_objects must be 1..{MAX_OBJECTS}, got {config.n_objects}")
    if not 0 <= config.n_pushable <= config.n_objects:
        raise SceneError(f"n_pushable must be 0..n_objects ({config.n_objects}), got {config.n_pushable}")
    sizes = {
        "block_size_m": config.block_size_m,
        "table_size_xy_m": config.table_size_xy_m,
        "region_size_xy_m": config.region_size_xy_m,
        "block_mass_kg": (config.block_mass_kg,),
        "table_top_z_m": (config.table_top_z_m,),
    }
    for name, values in sizes.items():
        if not all(np.isfinite(v) and v > 0 for v in values):
            raise SceneError(f"{name} must be positive and finite, got {values}")
    if config.min_gap_m < 0 or config.goal_gap_m < 0 or config.edge_margin_m < 0:
        raise SceneError("min_gap_m, goal_gap_m and edge_margin_m must be >= 0")
    if config.init_xy_m is not None and len(config.init_xy_m) != config.n_objects:
        raise SceneError(f"init_xy_m has {len(config.init_xy_m)} positions for {config.n_objects} objects")
    if any(config.region_size_xy_m[k] > config.table_size_xy_m[k] for k in range(2)):
        raise SceneError("the goal region is larger than the table")
    if config.solver_iterations is not None and config.solver_iterations < 1:
        raise SceneError(f"solver_iterations must be >= 1 (or None for the model's), got {config.solver_iterations}")


def _make_spec(config: SceneConfig, table: TableSpec, region: RegionSpec, objects) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(ROBOT_XML))
    if config.solver_iterations is not None:
        spec.option.iterations = config.solver_iterations
    home = _robot_home(spec)
    for key in list(spec.keys):
        spec.delete(key)
    spec.modelname = f"tiago_table_{len(objects)}obj"

    world = spec.worldbody
    world.add_light(pos=[0, 0, 3], dir=[0, 0, -1], diffuse=[0.8, 0.8, 0.8])
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1], rgba=[0.85, 0.85, 0.8, 1], group=2)
    world.add_camera(name="overview", pos=[-2.2, -1.6, 2.0], xyaxes=[0.6, -0.8, 0, 0.45, 0.34, 0.83])

    half_h = 0.5 * table.top_z
    tbl = world.add_body(name="table", pos=[*table.center_xy, half_h])
    tbl.add_geom(
        name="table_collision", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.5 * table.size_xy[0], 0.5 * table.size_xy[1], half_h], rgba=[0.6, 0.45, 0.3, 1],
    )
    tbl.add_geom(
        name="goal_region", type=mujoco.mjtGeom.mjGEOM_BOX, group=2, mass=0,
        pos=[region.center_xy[0] - table.center_xy[0], region.center_xy[1] - table.center_xy[1], half_h + 0.0005],
        size=[0.5 * region.size_xy[0], 0.5 * region.size_xy[1], 0.0005], rgba=[0.2, 0.7, 0.2, 1],
    )

    for obj in objects:
        body = world.add_body(name=obj.name, pos=list(obj.p_world_init), quat=_yaw_quat(obj.yaw_init))
        body.add_freejoint(name=f"{obj.name}_joint")
        body.add_geom(
            name=f"{obj.name}_geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5 * s for s in obj.size_m],
            mass=obj.mass_kg, rgba=[0.2, 0.3, 0.9, 1] if obj.graspable else [0.9, 0.25, 0.2, 1],
        )
    _add_pairs(spec, config, [o.name + "_geom" for o in objects])

    n_robot = len(home)
    qpos = list(home)
    for obj in objects:
        qpos += list(obj.p_world_init) + list(_yaw_quat(obj.yaw_init))
    bx, by, byaw = config.base_start
    qpos[0:3] = [bx, by, byaw]
    ctrl = qpos[:n_robot]
    spec.add_key(name="init", qpos=qpos, ctrl=ctrl)
    return spec


def _add_pairs(spec: mujoco.MjSpec, config: SceneConfig, object_geoms: list[str]) -> None:
    """The scene's contact set: every pair that can touch in the task, nothing else."""
    gripper = config.friction_block_gripper
    for i, obj in enumerate(object_geoms):
        spec.add_pair(geomname1=obj, geomname2="table_collision", condim=3, friction=_friction(config.friction_block_table))
        for geom in GRIPPER_GEOMS + ("wrist_collision",):
            spec.add_pair(geomname1=obj, geomname2=geom, condim=3, friction=_friction(gripper))
        for other in object_geoms[i + 1:]:
            spec.add_pair(geomname1=obj, geomname2=other, condim=3, friction=_friction(config.friction_block_block))
    for geom in ARM_CONTACT_GEOMS + (BASE_GEOM,):
        spec.add_pair(geomname1=geom, geomname2="table_collision", condim=ROBOT_TABLE_CONDIM)


def _friction(mu: float) -> list[float]:
    """A pair's 5 friction coefficients: sliding in both tangent directions, torsional, rolling."""
    return [mu, mu, 0.005, 0.0001, 0.0001]


def _robot_home(spec: mujoco.MjSpec) -> list[float]:
    model = spec.compile()
    return model.key(HOME_KEY).qpos.tolist()


def _yaw_quat(yaw: float) -> list[float]:
    return [float(np.cos(0.5 * yaw)), 0.0, 0.0, float(np.sin(0.5 * yaw))]
