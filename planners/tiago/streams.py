"""Stream functions of the TIAGo block domain (declared in planners/pddl/stream.pddl).

Each method is named like its stream ('-' as '_'). Generators yield one output tuple per call, or
None when that call failed; every call does a bounded amount of work (a few IK solves and RRT-Connect
queries with a time limit), so the solver's budget holds.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from planners.deadline import remaining_s
from planners.geometry.arm_motion import interpolate, path_is_valid, plan_joint_path
from planners.geometry.base_motion import plan_base_path
from planners.geometry.frames import make_T
from planners.geometry.push_motion import MAX_PUSH_STEPS, attached_target, joint_interpolation, push_step_count
from planners.geometry.samplers import (
    extent_along, footprint_half_extent, push_alignment, push_approaches, push_direction, resting_size, sample_placement,
    top_grasps,
)
from planners.tiago.values import Alignment, ArmTraj, BaseConf, BaseTraj, Grasp, ObjPose, Segment
from planners.tiago.world import BASE_LIMIT_M, FINGERS_OPEN_M, TiagoWorld

SWEPT_MARGIN_M = 0.25  # link radius + carried block + the other block's half diagonal, rounded up
JOINT_STEP_RAD = 0.05


@dataclass(frozen=True)
class StreamConfig:
    """Sizes [m], speeds [m/s], times [s]."""

    fingertip_clearance_m: float = 0.015  # fingertips above the table (top grasp, downward push)
    palm_clearance_m: float = 0.005  # palm above the block's top face (top grasp, downward push)
    max_grasp_width_m: float = 0.08
    held_fingers_m: float = 0.035  # fingers closed on a 7 cm block
    approach_lift_m: float = 0.12  # pre-grasp / pre-push height above the contact pose
    push_gap_m: float = 0.01  # fingers behind the block's back face before the push
    push_fingers_m: float = 0.02  # finger opening while aligning and pushing (both fingers on the face)
    push_speed_mps: float = 0.05
    max_push_deviation_m: float = 0.05  # of the interpolated push's ee path from the straight line
    pose_clearance_m: float = 0.005
    table_margin_m: float = 0.08  # table placements keep this far from the edge
    goal_margin_m: float = 0.02  # push goals keep the block this far inside the region
    goal_candidates: int = 4  # push goals: the nearest of this many region samples
    stop_distance_m: tuple[float, float] = (0.1, 0.4)  # intermediate push stops on the table, from the block
    sample_tries: int = 50
    # ee reach from the base centre in the plane, gripper pointing down / horizontal (measured with IK)
    reach_down_m: tuple[float, float] = (0.38, 0.80)
    reach_side_m: tuple[float, float] = (0.30, 0.88)
    base_tries: int = 30  # base samples per IK attempt before giving up
    reach_filter_m: tuple[float, float] = (0.40, 0.78)  # push goals' planar reach test: this band, then all of reach_down/side_m
    reach_filter_samples: int = 64
    reach_filter_margin_m: float = 0.02
    base_yaw_noise_rad: float = 0.5
    ik_attempts: int = 12  # base samples per IK stream call
    at_base_calls: int = 2  # calls before the fixed-base IK stream counts as exhausted
    rrt_time_s: float = 0.25
    transit_clearance_m: float = 0.02  # arm transits keep this far from the block they go for (servo lag)
    base_rrt_time_s: float = 0.5
    corner_clearance_m: float = 0.32  # base centre from the table sides at the corners of routes around it
    traj_check_stride: int = 2  # check every k-th configuration against other blocks


class TiagoStreams:
    """`rests`: the face each block rests on in this problem (ObjPose.rest; blocks not named stand
    upright). No skill turns a block onto another face, so every pose a stream makes keeps it."""

    def __init__(self, world: TiagoWorld, rng: np.random.Generator, config: StreamConfig = StreamConfig(),
                 rests: Mapping[str, np.ndarray] | None = None):
        self.world = world
        self.rng = rng
        self.config = config
        self.rests = dict(rests or {})
        scene = world.scene
        self.areas = {
            "table": (scene.table.center_xy, scene.table.size_xy, config.table_margin_m),
            "region": (scene.region.center_xy, scene.region.size_xy, 0.0),
        }
        self.corner_routes = table_corner_routes(scene.table.center_xy, scene.table.size_xy, config.corner_clearance_m)

    def functions(self) -> dict:
        """Stream name -> function, for every method that implements a stream."""
        return {name.replace("_", "-"): getattr(self, name) for name in STREAM_METHODS}

    # -- samplers ----------------------------------------------------------------------------
    def sample_pose(self, obj: str, area: str) -> Iterator[tuple | None]:
        center, size, margin = self.areas[area]
        while True:
            sample = sample_placement(self.rng, self._size(obj), center, size, self.world.support_z, None, margin)
            yield None if sample is None else (self._pose(obj, sample),)

    def sample_push_goal(self, obj: str, p1: ObjPose, area: str) -> Iterator[tuple | None]:
        """Into the region: the nearest of a few uniform samples that some base could push to from
        p1 (short pushes reach and succeed more often); on the table: a stop within push range
        that can be pushed to and from which the region can. Goals within the reliable reach band
        come first; only where there are none, goals within all the gripper's reach. The block
        keeps its yaw (it moves as if attached to the gripper)."""
        cfg = self.config
        reach_m = (min(cfg.reach_down_m[0], cfg.reach_side_m[0]), max(cfg.reach_down_m[1], cfg.reach_side_m[1]))
        while True:
            goal = self._push_goal(obj, p1, area, cfg.reach_filter_m) or self._push_goal(obj, p1, area, reach_m)
            yield None if goal is None else (goal,)

    def sample_grasp(self, obj: str) -> Iterator[tuple]:
        cfg, size, gripper = self.config, self._size(obj), self.world.gripper
        depth = min(-gripper.palm_front_m - cfg.palm_clearance_m, size[2] - gripper.tip_m - cfg.fingertip_clearance_m)
        grasps = top_grasps(size, depth, cfg.max_grasp_width_m)  # T_rest_ee
        T_obj_rest = make_T(np.zeros(3), self._rest(obj).T)
        for k in self.rng.permutation(len(grasps)):
            yield (Grasp(obj, T_obj_rest @ grasps[k]),)

    def sample_align(self, obj: str, p1: ObjPose, p2: ObjPose) -> Iterator[tuple]:
        """Pushes with the gripper pointing down, then horizontal across the push (which IK reaches
        less often), each both ways round."""
        if np.linalg.norm(p2.p_world[:2] - p1.p_world[:2]) < 1e-3:
            return
        cfg, size, gripper = self.config, self._size(obj), self.world.gripper
        height = size[2]
        down_height = max(gripper.tip_m + cfg.fingertip_clearance_m, height + cfg.palm_clearance_m + gripper.palm_front_m)
        approaches = push_approaches(push_direction(p1.p_world, p2.p_world))
        options = [(approaches[0], down_height, 0.0)]
        # a side push centres the fingers on the block's face, at half its height
        options += [(a, 0.5 * height, -0.5 * (gripper.tip_m + gripper.finger_back_m)) for a in approaches[1:]]
        order = [*self.rng.permutation(2), *(2 + self.rng.permutation(2 * len(options) - 2))]
        for k in order:
            approach, ee_height, shift = options[k // 2]
            T = push_alignment(
                p1.p_world, p1.yaw, p2.p_world, size, approach, gripper.finger_radius_m + cfg.push_gap_m,
                ee_height, self.world.support_z, shift, flip=bool(k % 2),
            )
            yield (Alignment(obj, p1, p2, T),)

    # -- kinematics and motions --------------------------------------------------------------
    def inverse_kinematics(self, obj: str, pose: ObjPose, grasp: Grasp) -> Iterator[tuple | None]:
        T_grasp = pose.T_world_obj @ grasp.T_obj_ee
        while True:
            yield self._with_sampled_base(T_grasp, lambda base, q: self._grasp_traj(obj, pose, grasp, base, q))

    def inverse_kinematics_at_base(self, obj: str, pose: ObjPose, grasp: Grasp, base: BaseConf) -> Iterator[tuple | None]:
        T_grasp = pose.T_world_obj @ grasp.T_obj_ee
        # test-reach-at-base gates this stream, but was only assumed for a pose sampled since the plan
        in_reach = self._in_reach(T_grasp, base)  # the same each call: checked once
        for _ in range(self.config.at_base_calls):
            if not in_reach:
                yield None
                continue
            solved = self._solve(base, T_grasp, self.world.arm_ik_joints, self._random_arm())
            traj = None if solved is None else self._grasp_traj(obj, pose, grasp, base, solved[1])
            yield None if traj is None else (traj,)

    def inverse_reachable_kinematics(self, obj: str, p1: ObjPose, p2: ObjPose, align: Alignment) -> Iterator[tuple | None]:
        """The base, torso and push-end arm configuration first (the end is the harder to reach),
        then the alignment configuration from there with the arm alone; the push between them is
        checked here too, so that the alignment is only certified when its push is possible."""
        T_end = attached_target(align.T_world_ee, p1.p_world, p2.p_world)
        start_xy = align.T_world_ee[:2, 3]
        while True:
            yield self._with_sampled_base(T_end, lambda base, q_end: self._align_traj(obj, align, base, q_end), start_xy)

    def plan_push_motion(self, obj, p1: ObjPose, p2: ObjPose, align: Alignment, base: BaseConf, t1: ArmTraj) -> Iterator[tuple | None]:
        """The push found with the alignment (see inverse_reachable_kinematics), then the retreat."""
        push = t1.push
        fingers = self.config.push_fingers_m
        retreat = self._retreat(base, push.path[-1], {obj: p2}, fingers)
        yield None if retreat is None else (self._traj("push", obj, base, (push, Segment(retreat[0], fingers, lift_to=retreat[1]))),)

    def plan_base_motion(self, q1: BaseConf, q2: BaseConf) -> Iterator[tuple | None]:
        limit = BASE_LIMIT_M - 0.3
        torso = max(q1.torso, q2.torso)  # drive with the torso up: the tucked arm clears the table
        while True:
            path = plan_base_path(
                lambda s: self.world.base_ok(s, torso), q1.xy_yaw, q2.xy_yaw, ((-limit, limit), (-limit, limit)),
                self._time_limit(self.config.base_rrt_time_s), self._seed(), self.corner_routes,
            )
            yield None if path is None else (BaseTraj(path, q1, q2, torso),)

    def test_reach_at_base(self, obj: str, pose: ObjPose, grasp: Grasp, base: BaseConf) -> bool:
        return self._in_reach(pose.T_world_obj @ grasp.T_obj_ee, base)

    # -- collision tests ---------------------------------------------------------------------
    def test_cfree_pose_pose(self, o1: str, p1: ObjPose, o2: str, p2: ObjPose) -> bool:
        return o1 == o2 or self.world.poses_clear(p1, p2, self.config.pose_clearance_m)

    def test_cfree_traj_pose(self, traj: ArmTraj, o2: str, p2: ObjPose) -> bool:
        if o2 == traj.obj:
            return True  # a skill's own block is an obstacle (or carried) when its motion is planned
        lo, hi = traj.swept_xy
        if np.any(p2.p_world[:2] < lo - SWEPT_MARGIN_M) or np.any(p2.p_world[:2] > hi + SWEPT_MARGIN_M):
            return True
        stride = self.config.traj_check_stride
        for seg in traj.segments:
            ok = self.world.arm_checker(traj.base, seg.fingers_m, {o2: p2}, seg.held, only_obj=o2)
            if not all(ok(q) for q in [*seg.path[::stride], seg.path[-1]]):
                return False
        return True

    # -- helpers -----------------------------------------------------------------------------
    @staticmethod
    def _time_limit(limit_s: float) -> float:
        """A motion planner's time limit, cut to the solver's remaining budget (at least 1 ms)."""
        return max(1e-3, min(limit_s, remaining_s()))

    def _seed(self) -> int:
        return int(self.rng.integers(1 << 30))

    def _random_arm(self) -> np.ndarray:
        w = self.world
        return np.clip(w.home_arm + self.rng.normal(0.0, 0.3, 7), w.arm_lower, w.arm_upper)

    def _solve(self, base: BaseConf, T_target: np.ndarray, joints, arm_init: np.ndarray):
        """IK from (base, arm_init): (BaseConf, arm) or None; the base turns and the torso lifts
        when `joints` include them."""
        w = self.world
        q = w.ik.solve(w.qpos(base, arm_init, FINGERS_OPEN_M), T_target, joints, q_nominal=w.qpos(base, w.home_arm, FINGERS_OPEN_M))
        if q is None:
            return None
        return BaseConf(base.x, base.y, float(q[w.base_adr[2]]), float(q[w.torso_adr])), q[w.arm_adr].copy()

    def _sample_base(self, target_xy: np.ndarray, also_xy: np.ndarray, reach_m: tuple[float, float]) -> BaseConf | None:
        """A base facing `target_xy` from a random direction, as close as the table allows (then up
        to 15 cm farther), with `target_xy` and `also_xy` both within `reach_m` of its centre."""
        cfg, w = self.config, self.world
        r_min, r_max = reach_m
        torso_high = w.torso_range[1]
        for _ in range(cfg.base_tries):
            psi = self.rng.uniform(-np.pi, np.pi)
            u = np.array([np.cos(psi), np.sin(psi)])
            yaw = float(psi + np.pi)
            r, r_blocked = r_min, w.base_blocked_along(target_xy, u, r_min, r_max)
            while r <= r_blocked:  # base_ok would refuse these without a query: step over them
                r += 0.02
            while r <= r_max and not w.base_ok(np.array([*(target_xy + r * u), yaw]), torso_high):
                r += 0.02
            if r > r_max:
                continue
            xy = target_xy + self.rng.uniform(r, min(r + 0.15, r_max)) * u
            if not (r_min <= np.linalg.norm(also_xy - xy) <= r_max and w.base_ok(np.array([*xy, yaw]), torso_high)):
                continue
            yaw += float(self.rng.uniform(-1.0, 1.0) * cfg.base_yaw_noise_rad)
            return BaseConf(float(xy[0]), float(xy[1]), yaw, float(self.rng.uniform(*w.torso_range)))
        return None

    def _with_sampled_base(self, T_target: np.ndarray, make_traj, also_xy: np.ndarray | None = None):
        """(BaseConf, ArmTraj) from a base sampled around the target (that also reaches `also_xy`),
        or None; stops early at the solver's deadline."""
        reach = self._reach(T_target)
        also_xy = T_target[:2, 3] if also_xy is None else also_xy
        for _ in range(self.config.ik_attempts):
            if remaining_s() <= 0:
                return None
            base = self._sample_base(T_target[:2, 3], also_xy, reach)
            if base is None:
                continue
            solved = self._solve(base, T_target, self.world.reach_ik_joints, self.world.home_arm)
            if solved is None:
                continue
            traj = make_traj(*solved)
            if traj is not None:
                return (solved[0], traj)
        return None

    def _reach(self, T_world_ee: np.ndarray) -> tuple[float, float]:
        """Horizontal reach band [m] of the ee from the base centre for this gripper orientation."""
        pointing_down = T_world_ee[2, 2] < -0.5
        return self.config.reach_down_m if pointing_down else self.config.reach_side_m

    def _in_reach(self, T_world_ee: np.ndarray, base: BaseConf) -> bool:
        """Whether the ee target is within the reach band of `base`'s centre (in the plane)."""
        r_min, r_max = self._reach(T_world_ee)
        return bool(r_min <= np.linalg.norm(T_world_ee[:2, 3] - base.xy_yaw[:2]) <= r_max)

    def _rest(self, obj: str) -> np.ndarray:
        return self.rests.get(obj, np.eye(3))

    def _size(self, obj: str) -> np.ndarray:
        """Block `obj`'s extents [m] along its resting frame's axes."""
        return resting_size(self.world.objects[obj].size_m, self._rest(obj))

    def _pose(self, obj: str, sample: tuple[np.ndarray, float]) -> ObjPose:
        """A sampled (centre, yaw) of `obj`, on the face it rests on."""
        return ObjPose(obj, *sample, self._rest(obj))

    def _sample_stop(self, block_size: np.ndarray, p1: ObjPose):
        """A table pose for the block (extents `block_size`) at a push distance from p1, or None."""
        center, size, margin = self.areas["table"]
        lo, hi = self.config.stop_distance_m
        r, psi = self.rng.uniform(lo, hi), self.rng.uniform(-np.pi, np.pi)
        p = p1.p_world.copy()
        p[:2] += r * np.array([np.cos(psi), np.sin(psi)])
        half = 0.5 * np.asarray(size) - margin - footprint_half_extent(block_size, p1.yaw)
        return (p, p1.yaw) if np.all(np.abs(p[:2] - np.asarray(center)) <= half) else None

    def _push_goal(self, obj: str, p1: ObjPose, area: str, band_m: tuple[float, float]) -> ObjPose | None:
        """One draw of sample_push_goal with the planar reach test's band `band_m`, or None."""
        cfg, block_size = self.config, self._size(obj)
        center, size, _ = self.areas[area]
        into_region = area == "region"
        candidates = []
        for _ in range(cfg.sample_tries):
            if into_region:
                sample = sample_placement(self.rng, block_size, center, size, self.world.support_z, p1.yaw, cfg.goal_margin_m)
            else:
                sample = self._sample_stop(block_size, p1)
            if sample is None:
                continue
            goal = self._pose(obj, sample)
            if self._push_reachable(p1, goal, band_m) and (into_region or self._region_reachable_from(goal, band_m)):
                candidates.append(goal)
                if len(candidates) == (cfg.goal_candidates if into_region else 1):
                    break
        return min(candidates, key=lambda g: np.linalg.norm(g.p_world[:2] - p1.p_world[:2]), default=None)

    def _push_reachable(self, p1: ObjPose, p2: ObjPose, band_m: tuple[float, float]) -> bool:
        """Whether some base position clear of the table has both ends of the push from p1 to p2
        within `band_m` of its centre (a cheap planar test before any IK)."""
        cfg, w = self.config, self.world
        d = push_direction(p1.p_world, p2.p_world)
        start = p1.p_world[:2] - d * (extent_along(self._size(p1.obj), p1.yaw, d) + cfg.push_gap_m)
        end = start + p2.p_world[:2] - p1.p_world[:2]
        lo, hi = band_m
        r = self.rng.uniform(lo, hi, cfg.reach_filter_samples)
        psi = self.rng.uniform(-np.pi, np.pi, cfg.reach_filter_samples)
        bases = end + r[:, None] * np.column_stack([np.cos(psi), np.sin(psi)])
        to_start = np.linalg.norm(bases - start, axis=1)
        for b in bases[(to_start >= lo) & (to_start <= hi)]:
            if w.base_clear_of_table(b, cfg.reach_filter_margin_m):
                return True
        return False

    def _region_reachable_from(self, p1: ObjPose, band_m: tuple[float, float]) -> bool:
        center, size, _ = self.areas["region"]
        block_size = self._size(p1.obj)
        for _ in range(self.config.goal_candidates):
            sample = sample_placement(self.rng, block_size, center, size, self.world.support_z, p1.yaw, self.config.goal_margin_m)
            if sample is not None and self._push_reachable(p1, self._pose(p1.obj, sample), band_m):
                return True
        return False

    def _lifted(self, T: np.ndarray) -> np.ndarray:
        T = T.copy()
        T[2, 3] += self.config.approach_lift_m
        return T

    def _approach(self, base, q_contact, T_contact, obstacles, fingers_m):
        """Arm path home -> above the contact pose -> contact pose, and the row where the straight
        descent starts; or None."""
        w = self.world
        ok = w.arm_checker(base, fingers_m, obstacles)
        if not ok(q_contact):
            return None
        solved = self._solve(base, self._lifted(T_contact), w.arm_ik_joints, q_contact)
        if solved is None:
            return None
        descent = interpolate(solved[1], q_contact, JOINT_STEP_RAD)
        if not path_is_valid(ok, descent):
            return None
        clear = w.arm_checker(base, fingers_m, obstacles, clearance_m=self.config.transit_clearance_m)
        transit = plan_joint_path(clear, w.home_arm, solved[1], w.arm_lower, w.arm_upper, self._time_limit(self.config.rrt_time_s), JOINT_STEP_RAD, self._seed())
        return None if transit is None else (np.vstack([transit, descent[1:]]), len(transit) - 1)

    def _retreat(self, base, q_contact, obstacles, fingers_m):
        """Arm path contact pose -> straight up -> home and the row where the lift ends, or None."""
        w = self.world
        solved = self._solve(base, self._lifted(w.ee_pose_at(base, q_contact)), w.arm_ik_joints, q_contact)
        if solved is None:
            return None
        lift = interpolate(q_contact, solved[1], JOINT_STEP_RAD)
        if not path_is_valid(w.arm_checker(base, fingers_m, obstacles), lift):
            return None
        transit = self.path_home(base, solved[1], obstacles, fingers_m)
        return None if transit is None else (np.vstack([lift, transit[1:]]), len(lift) - 1)

    def path_home(self, base: BaseConf, arm: np.ndarray, obstacles: dict[str, ObjPose], fingers_m: float,
                  clearance_m: float = 0.0) -> np.ndarray | None:
        """Arm path from `arm` to home at `base`, `clearance_m` clear of the `obstacles` blocks, or None."""
        w = self.world
        ok = w.arm_checker(base, fingers_m, obstacles, clearance_m=clearance_m)
        return plan_joint_path(ok, arm, w.home_arm, w.arm_lower, w.arm_upper, self._time_limit(self.config.rrt_time_s), JOINT_STEP_RAD, self._seed())

    def _grasp_traj(self, obj: str, pose: ObjPose, grasp: Grasp, base: BaseConf, q_grasp: np.ndarray) -> ArmTraj | None:
        """One arm path home -> grasp serves pick (approach open, back holding) and place (approach
        holding, back open), so it must be free both with and without the block in the hand."""
        cfg, w = self.config, self.world
        held = (obj, np.linalg.inv(grasp.T_obj_ee))
        approach = self._approach(base, q_grasp, pose.T_world_obj @ grasp.T_obj_ee, {obj: pose}, FINGERS_OPEN_M)
        if approach is None or not path_is_valid(w.arm_checker(base, cfg.held_fingers_m, held=held), approach[0]):
            return None
        return self._traj("grasp", obj, base, (Segment(approach[0], cfg.held_fingers_m, held, approach[1]),))

    def _align_traj(self, obj: str, align: Alignment, base: BaseConf, q_push_end: np.ndarray) -> ArmTraj | None:
        """Alignment configuration (arm IK from the push end), the push, and the approach."""
        cfg, w = self.config, self.world
        solved = self._solve(base, align.T_world_ee, w.arm_ik_joints, q_push_end)
        if solved is None:
            return None
        q_align = solved[1]
        p1, p2 = align.start.p_world, align.goal.p_world
        n_steps = push_step_count(np.linalg.norm(p2 - p1), q_push_end - q_align, cfg.push_speed_mps)
        if n_steps > MAX_PUSH_STEPS:
            return None
        push = joint_interpolation(q_align, q_push_end, n_steps)
        held = (obj, np.linalg.inv(align.T_world_ee) @ align.start.T_world_obj)
        if self._push_deviation(base, push) > cfg.max_push_deviation_m or not path_is_valid(
            w.arm_checker(base, cfg.push_fingers_m, held=held, held_on_table=True), push
        ):
            return None
        approach = self._approach(base, q_align, align.T_world_ee, {obj: align.start}, cfg.push_fingers_m)
        if approach is None:
            return None
        segment = Segment(approach[0], cfg.push_fingers_m, contact_from=approach[1])
        return self._traj("align", obj, base, (segment,), Segment(push, cfg.push_fingers_m, held))

    def _push_deviation(self, base: BaseConf, push: np.ndarray) -> float:
        """Largest distance [m] of the ee from the straight line between its ends along `push`."""
        w = self.world
        p = np.array([w.ee_pose_at(base, q)[:3, 3] for q in push])
        chord = p[-1] - p[0]
        s = np.clip((p - p[0]) @ chord / max(chord @ chord, 1e-12), 0.0, 1.0)
        return float(np.max(np.linalg.norm(p - (p[0] + s[:, None] * chord), axis=1)))

    def _traj(self, kind: str, obj: str, base: BaseConf, segments: tuple[Segment, ...], push=None) -> ArmTraj:
        """An ArmTraj with the xy bounds swept by the arm links (for quick collision-test rejects)."""
        w = self.world
        lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
        for seg in segments:
            for q in seg.path:
                w.checker.update(w.qpos(base, q, seg.fingers_m))
                xy = w.checker.data.geom_xpos[list(w.arm_geom_ids), :2]
                lo, hi = np.minimum(lo, xy.min(axis=0)), np.maximum(hi, xy.max(axis=0))
        return ArmTraj(kind, obj, base, segments, np.stack([lo, hi]), push)


def table_corner_routes(center_xy, size_xy, clearance_m: float) -> list[np.ndarray]:
    """Routes around a table: via one corner, or two neighbouring corners in either order."""
    half = 0.5 * np.asarray(size_xy) + clearance_m
    corners = [np.asarray(center_xy) + half * s for s in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    routes = [c[None] for c in corners]
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        routes += [np.stack([a, b]), np.stack([b, a])]
    return routes


STREAM_METHODS = (
    "sample_pose", "sample_push_goal", "sample_grasp", "sample_align", "inverse_kinematics", "inverse_kinematics_at_base",
    "inverse_reachable_kinematics", "plan_push_motion", "plan_base_motion", "test_reach_at_base", "test_cfree_pose_pose",
    "test_cfree_traj_pose",
)
