"""Run a solved plan in MuJoCo (C) on the scene's dynamics model.

Every skill drives position servos at the 20 Hz control rate (10 physics steps of 5 ms each):
- move_base: the torso to its driving height, then the base servos along the planned
  turn-in-place / straight-drive path at bounded speeds, then the torso to the goal's height;
- pick / place: the arm along the planned path to the grasp, the fingers close or open, and the arm
  back home. While held, the block is attached to the gripper: after every physics step it is put
  back at the pose relative to the ee it had when the fingers closed, at rest. (With the scene's
  4-iteration solver, friction alone lets the block slide out of the fingers when the arm swings it
  home; the attachment is the documented substitute.)
- align: the arm to the pre-push configuration beside the block (fingers at the push opening);
- push: a PushSkill (default ScriptedPush, open loop), then the planned retreat home (or, when the
  skill left the arm or the block off plan, straight up and home around the blocks where they are:
  see _retreat).
Each push's outcome (the block within 5 cm of its goal and inside the region, and how far it tipped)
is recorded.
An optional observer `on_step(model, data)` sees the state after the reset and after every control
step (to record frames or trajectories); it must not change `data`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from models.robot import ARM_JOINTS, BASE_JOINTS, EE_SITE, FINGER_JOINTS, TORSO_JOINT
from models.scene import Scene
from mjx_tamp.errors import PlanningError
from planners.geometry.frames import R_from_quat, make_T, resting_frame, wrap_angle
from planners.geometry.samplers import resting_size
from planners.geometry.push_motion import CONTROL_HZ, MAX_DQ_RAD
from planners.plan import Plan, Step
from planners.tiago.problem import RESTING_TOL_M
from planners.tiago.skills import PushRequest, PushSkill, ScriptedPush
from planners.tiago.streams import TiagoStreams
from planners.tiago.values import ArmTraj, BaseConf, BaseTraj, ObjPose, WorldState
from planners.tiago.world import FINGERS_OPEN_M, TiagoWorld

PUSH_SUCCESS_RADIUS_M = 0.05
ARM_AT_TARGET_RAD = 1e-9  # arm targets this close to a path's first row start on it
TIPPED_RAD = 0.05  # a block tilted more than this from its nearest face-down orientation is not resting on a face
ON_PLAN_TOL_M = 0.01  # a block's centre this close to where the plan put it (in the plane) is on plan
ON_PLAN_TOL_RAD = 0.15  # and turned at most this far from the planned yaw


@dataclass(frozen=True)
class ExecutionConfig:
    base_speed_mps: float = 0.4
    base_turn_rps: float = 1.0  # [rad/s]
    arm_step_rad: float = 0.05  # largest arm joint target change per control step (1 rad/s)
    contact_step_rad: float = 0.01  # the same near a block (0.2 rad/s)
    torso_speed_mps: float = 0.1
    settle_steps: int = 10
    grip_steps: int = 20  # closing or opening the fingers [control steps]
    lift_step_m: float = 0.005  # ee rise per control step off a block where a push skill left the arm


@dataclass
class PushOutcome:
    obj: str
    p_world_goal: np.ndarray
    p_world_final: np.ndarray
    error_m: float
    in_region: bool  # the block's centre ends inside the goal region
    goal_in_region: bool  # False for a stop on the table on the way
    qpos_start: np.ndarray  # after align: where a learned push would start
    ctrl_start: np.ndarray
    steps: int
    tilt_rad: float = float("nan")  # between world up and the block axis that was up before the push (NaN: not measured)

    @classmethod
    def measure(cls, scene: Scene, obj: str, p_world_goal: np.ndarray, p_world_final: np.ndarray,
                qpos_start: np.ndarray, ctrl_start: np.ndarray, steps: int, tilt_rad: float = float("nan")) -> "PushOutcome":
        """The outcome of a push of `obj` toward `p_world_goal` that left it at `p_world_final`."""
        return cls(obj, p_world_goal.copy(), p_world_final.copy(), float(np.linalg.norm(p_world_final[:2] - p_world_goal[:2])),
                   block_in_region(scene, p_world_final), scene.region.contains_xy(p_world_goal[:2]), qpos_start, ctrl_start,
                   steps, tilt_rad)

    @property
    def tipped(self) -> bool:
        return self.tilt_rad > TIPPED_RAD

    @property
    def success(self) -> bool:
        """Within 5 cm of the requested goal, and inside the region when the goal is."""
        return self.error_m < PUSH_SUCCESS_RADIUS_M and (self.in_region or not self.goal_in_region)


@dataclass
class ExecutionResult:
    skills: list[str] = field(default_factory=list)
    pushes: list[PushOutcome] = field(default_factory=list)
    blocks_in_region: dict[str, bool] = field(default_factory=dict)
    control_steps: int = 0
    replans: int = 0  # attempts to solve again from an observed state (planners.tiago.replan)
    replan_error: str = ""  # why the latest failed attempt failed, if one did

    @property
    def task_success(self) -> bool:
        return bool(self.blocks_in_region) and all(self.blocks_in_region.values())


class Executor:
    def __init__(self, scene: Scene, config: ExecutionConfig = ExecutionConfig(), push_skill: Callable[[], PushSkill] = ScriptedPush,
                 on_step: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None):
        self.scene = scene
        self.config = config
        self.push_skill = push_skill
        self.on_step = on_step
        self.model = scene.model()
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.n_substeps = max(1, round(1.0 / CONTROL_HZ / m.opt.timestep))
        self.act_base = np.array([m.actuator(j).id for j in BASE_JOINTS])
        self.act_torso = m.actuator(TORSO_JOINT).id
        self.act_arm = np.array([m.actuator(j).id for j in ARM_JOINTS])
        self.act_fingers = np.array([m.actuator(j).id for j in FINGER_JOINTS])
        self.arm_range = m.actuator_ctrlrange[self.act_arm].copy()
        self.arm_qpos = np.array([m.joint(j).qposadr[0] for j in ARM_JOINTS])
        self.base_qpos = np.array([m.joint(j).qposadr[0] for j in BASE_JOINTS])
        self.torso_qpos = int(m.joint(TORSO_JOINT).qposadr[0])
        self.arm_dof = np.array([m.joint(j).dofadr[0] for j in ARM_JOINTS])
        self.specs = {o.name: o for o in scene.objects}
        self.obj_adr = {o.name: int(m.joint(f"{o.name}_joint").qposadr[0]) for o in scene.objects}
        self.obj_dof = {o.name: int(m.joint(f"{o.name}_joint").dofadr[0]) for o in scene.objects}
        self.ee_site = m.site(EE_SITE).id
        self.held: tuple[str, np.ndarray] | None = None  # (block, T_ee_obj) while attached
        self._streams: TiagoStreams | None = None  # plans paths home from unplanned push ends (made when needed)

    def run(self, plan: Plan) -> ExecutionResult:
        """Reset to the scene's initial state and execute every step of `plan`."""
        self.reset()
        result = ExecutionResult()
        for step in plan.steps:
            self.step(step, result)
        self.finish(result)
        return result

    def reset(self) -> None:
        """The scene's initial state, nothing held."""
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key("init").id)
        mujoco.mj_forward(self.model, self.data)
        self.held = None
        self._observe()

    def step(self, step: Step, result: ExecutionResult) -> None:
        """Execute one plan step from the current state."""
        getattr(self, f"_{step.name}")(step, result)
        result.skills.append(step.name)

    def finish(self, result: ExecutionResult) -> None:
        """Record which blocks end inside the region."""
        result.blocks_in_region = self.blocks_in_region()

    def blocks_in_region(self) -> dict[str, bool]:
        return {obj.name: block_in_region(self.scene, self.block_frame(obj.name)[0]) for obj in self.scene.objects}

    # -- skills ------------------------------------------------------------------------------
    def _move_base(self, step: Step, result: ExecutionResult) -> None:
        traj: BaseTraj = step.args["t"]
        cfg = self.config
        self._torso_to(traj.torso_drive, result)
        yaw0 = self.data.ctrl[self.act_base[2]]
        for target in _timed(traj.path, cfg.base_speed_mps / CONTROL_HZ, cfg.base_turn_rps / CONTROL_HZ):
            # keep the yaw servo target continuous with the current one (the path may wrap)
            yaw = yaw0 + wrap_angle(target[2] - yaw0)
            self.data.ctrl[self.act_base] = (target[0], target[1], yaw)
            yaw0 = yaw
            self._control_step(result)
        self._torso_to(traj.goal.torso, result)
        self._settle(result)

    def _pick(self, step: Step, result: ExecutionResult) -> None:
        seg = step.args["t"].segments[0]
        self._fingers(FINGERS_OPEN_M, result, wait=False)
        self._approach(seg, result)
        self._fingers(0.0, result)
        self.held = (step.args["o"], np.linalg.inv(self._T_world_ee()) @ self._T_world_obj(step.args["o"]))
        self._withdraw(seg, result)

    def _place(self, step: Step, result: ExecutionResult) -> None:
        seg = step.args["t"].segments[0]
        self._approach(seg, result)
        self.held = None
        self._fingers(FINGERS_OPEN_M, result)
        self._withdraw(seg, result)

    def _align(self, step: Step, result: ExecutionResult) -> None:
        seg = step.args["t"].segments[0]
        self._fingers(seg.fingers_m, result)
        self._approach(seg, result)

    def _push(self, step: Step, result: ExecutionResult) -> None:
        traj: ArmTraj = step.args["t2"]
        push, retreat = traj.segments
        goal = step.args["p2"].p_world
        request = PushRequest(traj.obj, goal.copy(), push.path)
        qpos_start, ctrl_start = self.data.qpos.copy(), self.data.ctrl.copy()
        R_start = self.block_frame(traj.obj)[1]
        skill = self.push_skill()
        skill.start(self.model, self.data, request)
        n = 0
        while n < request.max_steps:
            action = skill.act(self.model, self.data)
            if action is None:
                break
            ctrl = self.data.ctrl[self.act_arm] + np.clip(action, -1.0, 1.0) * MAX_DQ_RAD
            self.data.ctrl[self.act_arm] = np.clip(ctrl, self.arm_range[:, 0], self.arm_range[:, 1])
            self._control_step(result)
            n += 1
        self._settle(result)
        p_world_final, R_final = self.block_frame(traj.obj)
        result.pushes.append(PushOutcome.measure(self.scene, traj.obj, goal, p_world_final, qpos_start, ctrl_start, n,
                                                 tipped_by(R_start, R_final)))
        self._retreat(retreat, result, self.rests_as_planned(step.args["p2"]))

    def _retreat(self, seg, result: ExecutionResult, block_on_plan: bool) -> None:
        """Along a push's retreat home. The plan's retreat starts where the scripted push ends and keeps
        clear of the block at its goal; it is followed when the arm and the block are there. When the
        push skill left the arm elsewhere (a learned push, or a push cut short) or the block off plan
        (the plan's retreat may sweep through it and tip it over), the gripper first rises straight up
        from where it is to the height of the plan's lift, then goes home along a path planned there
        around every block where it is (_path_home; when none is found, it joins the plan's retreat at
        the top of its lift). Either way it does not sweep back to the planned push end through the block."""
        if block_on_plan and np.max(np.abs(self.data.ctrl[self.act_arm] - seg.path[0])) <= ARM_AT_TARGET_RAD:
            self._arm_along(seg.path, result)
            return
        scratch = mujoco.MjData(self.model)
        scratch.qpos[:] = self.data.qpos
        scratch.qpos[self.arm_qpos] = seg.path[seg.lift_to]
        mujoco.mj_kinematics(self.model, scratch)
        self._lift_ee(scratch.site_xpos[self.ee_site, 2] - self.data.site_xpos[self.ee_site, 2], result)
        path = self._path_home(seg.fingers_m)
        self._arm_along(seg.path[seg.lift_to:] if path is None else path, result)

    def _path_home(self, fingers_m: float) -> np.ndarray | None:
        """An arm path home from the current configuration around every block where it is, keeping the
        transit clearance from them where it can (the arm lags its servo targets); None when a block is
        not resting on a face (no model of it) or the planner finds none."""
        try:
            state = self.observed_state()
        except PlanningError:
            return None
        if self._streams is None:
            self._streams = TiagoStreams(TiagoWorld(self.scene), np.random.default_rng(self.scene.config.seed))
        arm = self.data.qpos[self.arm_qpos].copy()
        for clearance_m in (self._streams.config.transit_clearance_m, 0.0):
            path = self._streams.path_home(state.base, arm, dict(state.poses), fingers_m, clearance_m)
            if path is not None:
                return path
        return None

    def _lift_ee(self, height_m: float, result: ExecutionResult) -> None:
        """The ee site straight up by `height_m` from where it is, by differential IK on the arm joints
        (least-norm joint steps), at most `lift_step_m` per control step."""
        n = max(1, int(np.ceil(height_m / self.config.lift_step_m)))
        jacp = np.zeros((3, self.model.nv))
        for _ in range(n):
            mujoco.mj_jacSite(self.model, self.data, jacp, None, self.ee_site)
            dq = np.linalg.lstsq(jacp[:, self.arm_dof], np.array([0.0, 0.0, height_m / n]), rcond=None)[0]
            self.data.ctrl[self.act_arm] = np.clip(self.data.ctrl[self.act_arm] + dq, self.arm_range[:, 0], self.arm_range[:, 1])
            self._control_step(result)

    # -- servo helpers -----------------------------------------------------------------------
    def _control_step(self, result: ExecutionResult) -> None:
        if self.held is None:
            mujoco.mj_step(self.model, self.data, nstep=self.n_substeps)
        else:
            for _ in range(self.n_substeps):
                mujoco.mj_step(self.model, self.data)
                self._attach()
        result.control_steps += 1
        self._observe()

    def _observe(self) -> None:
        if self.on_step is not None:
            self.on_step(self.model, self.data)

    def _attach(self) -> None:
        name, T_ee_obj = self.held
        T = self._T_world_ee() @ T_ee_obj
        adr, dof = self.obj_adr[name], self.obj_dof[name]
        self.data.qpos[adr:adr + 3] = T[:3, 3]
        mujoco.mju_mat2Quat(self.data.qpos[adr + 3:adr + 7], T[:3, :3].ravel())
        self.data.qvel[dof:dof + 6] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    def _T_world_ee(self) -> np.ndarray:
        return make_T(self.data.site_xpos[self.ee_site].copy(), self.data.site_xmat[self.ee_site].reshape(3, 3).copy())

    def _T_world_obj(self, name: str) -> np.ndarray:
        return make_T(*self.block_frame(name))

    def _settle(self, result: ExecutionResult) -> None:
        for _ in range(self.config.settle_steps):
            self._control_step(result)

    def _approach(self, seg, result: ExecutionResult) -> None:
        """Along a segment to its end; the straight last approach slowly, after the arm has settled."""
        k = len(seg.path) if seg.contact_from is None else seg.contact_from + 1
        self._arm_along(seg.path[:k], result)
        self._settle(result)
        self._arm_along(seg.path[k:], result, self.config.contact_step_rad)
        self._settle(result)

    def _withdraw(self, seg, result: ExecutionResult) -> None:
        """Back along a segment: slowly out of contact, then home."""
        backward = seg.path[::-1]
        n_contact = 0 if seg.contact_from is None else len(seg.path) - seg.contact_from
        self._arm_along(backward[:n_contact], result, self.config.contact_step_rad)
        self._arm_along(backward[n_contact:], result)

    def _arm_along(self, path: np.ndarray, result: ExecutionResult, step_rad: float | None = None) -> None:
        """Arm targets along `path`, starting from the current targets, at most `step_rad`
        (default arm_step_rad) per control step."""
        step_rad = self.config.arm_step_rad if step_rad is None else step_rad
        current = self.data.ctrl[self.act_arm].copy()
        waypoints = np.vstack([current, path])
        for a, b in zip(waypoints[:-1], waypoints[1:]):
            n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step_rad)))
            for s in np.linspace(0.0, 1.0, n + 1)[1:]:
                self.data.ctrl[self.act_arm] = a + s * (b - a)
                self._control_step(result)

    def _fingers(self, opening_m: float, result: ExecutionResult, wait: bool = True) -> None:
        self.data.ctrl[self.act_fingers] = opening_m
        for _ in range(self.config.grip_steps if wait else 0):
            self._control_step(result)

    def _torso_to(self, height_m: float, result: ExecutionResult) -> None:
        start = float(self.data.ctrl[self.act_torso])
        n = max(1, int(np.ceil(abs(height_m - start) / (self.config.torso_speed_mps / CONTROL_HZ))))
        for s in np.linspace(0.0, 1.0, n + 1)[1:]:
            self.data.ctrl[self.act_torso] = start + s * (height_m - start)
            self._control_step(result)

    def observed_state(self) -> WorldState:
        """The base and the blocks as they are in the simulation, each on the face it rests on (a
        block tipped over rests on a side), put exactly at its resting height; PlanningError for a
        block that is not resting on a face on the table (leaning, or off the table)."""
        base = self.data.qpos[self.base_qpos]
        poses = {spec.name: self.resting_pose(spec.name) for spec in self.scene.objects}
        return WorldState(BaseConf(*map(float, base), float(self.data.qpos[self.torso_qpos])), poses)

    def resting_pose(self, name: str) -> ObjPose:
        """Block `name`'s pose as it rests on the table (see observed_state)."""
        table, spec = self.scene.table, self.specs[name]
        p_world, R = self.block_frame(name)
        R_rest, yaw, tilt = resting_frame(R)
        z_resting = table.top_z + 0.5 * resting_size(spec.size_m, R_rest)[2]
        if tilt > TIPPED_RAD or abs(p_world[2] - z_resting) > RESTING_TOL_M or not table.supports(p_world):
            raise PlanningError(f"{spec.name} is not resting on a face on the table (centre {np.round(p_world, 4).tolist()} m, "
                                f"{tilt:.2f} rad from its nearest face-down orientation): no plan can start from this state")
        p_world[2] = z_resting
        return ObjPose(spec.name, p_world, yaw, R_rest)

    def rests_as_planned(self, planned: ObjPose) -> bool:
        """Block `planned.obj` rests on the planned face, within ON_PLAN_TOL_M of the planned centre and
        ON_PLAN_TOL_RAD of the planned yaw (modulo the turns that map its footprint onto itself: a
        quarter turn standing up, a half turn on a side)."""
        try:
            pose = self.resting_pose(planned.obj)
        except PlanningError:  # leaning, or off the table
            return False
        if not np.array_equal(pose.rest, planned.rest):
            return False
        footprint = resting_size(self.specs[planned.obj].size_m, pose.rest)[:2]
        symmetric_turns = 4.0 if np.isclose(footprint[0], footprint[1]) else 2.0  # per full turn
        turn = abs(wrap_angle(symmetric_turns * (pose.yaw - planned.yaw))) / symmetric_turns
        return float(np.linalg.norm(pose.p_world[:2] - planned.p_world[:2])) <= ON_PLAN_TOL_M and turn <= ON_PLAN_TOL_RAD

    def block_frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Block `name`'s centre [m] and rotation matrix in the world frame."""
        adr = self.obj_adr[name]
        return self.data.qpos[adr:adr + 3].copy(), R_from_quat(self.data.qpos[adr + 3:adr + 7])


def block_in_region(scene: Scene, p_world: np.ndarray) -> bool:
    """A block's centre at `p_world` [m] is inside the goal region, above the table top."""
    return bool(scene.region.contains_xy(p_world[:2]) and p_world[2] > scene.table.top_z)


def tipped_by(R_world_start: np.ndarray, R_world_final: np.ndarray) -> float:
    """Angle [rad] between world up and the block axis that was nearest up at the start."""
    up_obj = resting_frame(R_world_start)[0][2]  # that axis in the block's frame: the resting rotation's last row
    return float(np.arccos(np.clip(R_world_final[2] @ up_obj, -1.0, 1.0)))


def _timed(path: np.ndarray, max_step_m: float, max_step_rad: float) -> list[np.ndarray]:
    """Resample a base path so that each control step moves at most the given amounts."""
    out = []
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(max(np.linalg.norm(b[:2] - a[:2]) / max_step_m, abs(b[2] - a[2]) / max_step_rad))))
        out += [a + s * (b - a) for s in np.linspace(0.0, 1.0, n + 1)[1:]]
    return out
