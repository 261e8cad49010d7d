"""Planar base paths a differential drive can follow: turn in place, drive straight, turn.

`diff_drive_path(waypoints)` turns a list of (x, y, yaw) waypoints into a dense path of such motions
(driving forward or backward, whichever needs less turning; a NaN yaw at an intermediate waypoint
means "no turn there"). `plan_base_path` tries the direct turn-drive-turn path, then the given via
routes (e.g. around the corners of a table), shortest first, then OMPL RRT-Connect in SE(2), and
returns a converted path only when every state of it is valid.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from planners.geometry import ompl_setup
from planners.geometry.frames import wrap_angle

LINEAR_STEP_M = 0.02
ANGULAR_STEP_RAD = 0.05
MIN_DRIVE_M = 1e-4


def _turn(x: float, y: float, yaw_from: float, yaw_to: float) -> np.ndarray:
    delta = wrap_angle(yaw_to - yaw_from)
    n = max(1, int(np.ceil(abs(delta) / ANGULAR_STEP_RAD)))
    yaws = yaw_from + delta * np.linspace(0.0, 1.0, n + 1)[1:]
    return np.column_stack([np.full(n, x), np.full(n, y), yaws])


def _drive(xy_from: np.ndarray, xy_to: np.ndarray, yaw: float) -> np.ndarray:
    n = max(1, int(np.ceil(np.linalg.norm(xy_to - xy_from) / LINEAR_STEP_M)))
    s = np.linspace(0.0, 1.0, n + 1)[1:, None]
    xy = xy_from + (xy_to - xy_from) * s
    return np.column_stack([xy, np.full(n, yaw)])


def diff_drive_path(waypoints: np.ndarray) -> np.ndarray:
    """Dense (N, 3) path through `waypoints` using only in-place turns and straight drives."""
    waypoints = np.asarray(waypoints, float)
    path = [waypoints[:1]]
    yaw = waypoints[0, 2]
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        step = b[:2] - a[:2]
        if np.linalg.norm(step) > MIN_DRIVE_M:
            heading = float(np.arctan2(step[1], step[0]))
            reverse = wrap_angle(heading + np.pi)
            heading = heading if abs(wrap_angle(heading - yaw)) <= abs(wrap_angle(reverse - yaw)) else reverse
            path.append(_turn(a[0], a[1], yaw, heading))
            path.append(_drive(a[:2], b[:2], heading))
            yaw = heading
        if not np.isnan(b[2]):
            path.append(_turn(b[0], b[1], yaw, b[2]))
            yaw = yaw + wrap_angle(b[2] - yaw)
    return np.vstack(path)


def is_diff_drive_feasible(path: np.ndarray, tol: float = 1e-6) -> bool:
    """Every step either keeps (x, y) and turns, or moves along the current heading (either way)."""
    for a, b in zip(path[:-1], path[1:]):
        step = b[:2] - a[:2]
        if np.linalg.norm(step) <= tol:
            continue
        if abs(wrap_angle(b[2] - a[2])) > tol:
            return False
        lateral = -np.sin(a[2]) * step[0] + np.cos(a[2]) * step[1]
        if abs(lateral) > tol * max(1.0, np.linalg.norm(step)) + 1e-9:
            return False
    return True


def plan_base_path(
    is_valid: Callable[[np.ndarray], bool],
    start: np.ndarray,
    goal: np.ndarray,
    bounds_xy: tuple[tuple[float, float], tuple[float, float]],
    time_limit_s: float = 0.5,
    seed: int | None = None,
    via_routes: Sequence[np.ndarray] = (),
) -> np.ndarray | None:
    """A dense diff-drive path from `start` to `goal` (x [m], y [m], yaw [rad]) whose states are all
    valid; `via_routes` are (K, 2) lists of intermediate xy waypoints to try before sampling."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    routes = [np.stack([start, goal])]
    for via in via_routes:
        routes.append(np.vstack([start, np.column_stack([via, np.full(len(via), np.nan)]), goal]))
    routes.sort(key=lambda r: float(np.sum(np.linalg.norm(np.diff(r[:, :2], axis=0), axis=1))))
    for route in routes:
        path = diff_drive_path(route)
        if all(is_valid(s) for s in path):
            return path
    ompl_setup.quiet()
    if seed is not None:
        ompl_setup.seed(seed)
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    for i, (low, high) in enumerate(bounds_xy):
        bounds.setLow(i, float(low))
        bounds.setHigh(i, float(high))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(lambda s: bool(is_valid(np.array([s.getX(), s.getY(), s.getYaw()]))))
    extent = float(np.hypot(bounds_xy[0][1] - bounds_xy[0][0], bounds_xy[1][1] - bounds_xy[1][0]))
    setup.getSpaceInformation().setStateValidityCheckingResolution(LINEAR_STEP_M / extent)
    s, g = space.allocState(), space.allocState()
    for state, value in ((s, start), (g, goal)):
        state.setX(float(value[0]))
        state.setY(float(value[1]))
        state.setYaw(wrap_angle(float(value[2])))  # SE(2) states keep yaw in [-pi, pi)
    setup.setStartAndGoalStates(s, g)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    deadline = time.perf_counter() + time_limit_s
    while (remaining := deadline - time.perf_counter()) > 0:
        setup.clear()
        if not setup.solve(remaining) or not setup.haveExactSolutionPath():
            return None
        setup.getPathSimplifier().simplifyMax(setup.getSolutionPath())  # to convergence: CPU-load independent
        solution = setup.getSolutionPath()
        waypoints = np.array([
            [solution.getState(k).getX(), solution.getState(k).getY(), solution.getState(k).getYaw()]
            for k in range(solution.getStateCount())
        ])
        waypoints[0], waypoints[-1] = start, goal
        path = diff_drive_path(waypoints)
        if all(is_valid(q) for q in path):  # the turns and the finer steps may still graze an obstacle
            return path
    return None
