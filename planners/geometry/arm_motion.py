"""Joint-space motion planning: straight line when free, else OMPL RRT-Connect.

`plan_joint_path(is_valid, q_start, q_goal, lower, upper, ...)` returns a dense collision-checked path
(rows are configurations, consecutive rows at most `max_step_rad` apart in every joint) or None.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from planners.geometry import ompl_setup

DEFAULT_MAX_STEP_RAD = 0.05


def interpolate(q_a: np.ndarray, q_b: np.ndarray, max_step: float) -> np.ndarray:
    """Rows from q_a to q_b (both included), no joint moving more than `max_step` per row."""
    n = max(1, int(np.ceil(np.max(np.abs(q_b - q_a)) / max_step)))
    return q_a + (q_b - q_a) * np.linspace(0.0, 1.0, n + 1)[:, None]


def densify(waypoints: np.ndarray, max_step: float) -> np.ndarray:
    parts = [interpolate(a, b, max_step)[:-1] for a, b in zip(waypoints[:-1], waypoints[1:])]
    return np.vstack(parts + [waypoints[-1:]])


def path_is_valid(is_valid: Callable[[np.ndarray], bool], path: np.ndarray) -> bool:
    return all(is_valid(q) for q in path)


def plan_joint_path(
    is_valid: Callable[[np.ndarray], bool],
    q_start: np.ndarray,
    q_goal: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    time_limit_s: float = 0.3,
    max_step_rad: float = DEFAULT_MAX_STEP_RAD,
    seed: int | None = None,
) -> np.ndarray | None:
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    if not (is_valid(q_start) and is_valid(q_goal)):
        return None
    straight = interpolate(q_start, q_goal, max_step_rad)
    if path_is_valid(is_valid, straight):
        return straight
    ompl_setup.quiet()
    if seed is not None:
        ompl_setup.seed(seed)
    n = len(q_start)
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    buffer = np.empty(n)

    def check(state) -> bool:
        for i in range(n):
            buffer[i] = state[i]
        return bool(is_valid(buffer))

    setup.setStateValidityChecker(check)
    extent = float(np.linalg.norm(np.asarray(upper) - np.asarray(lower)))
    setup.getSpaceInformation().setStateValidityCheckingResolution(max_step_rad / extent)
    start, goal = space.allocState(), space.allocState()
    for i in range(n):
        start[i], goal[i] = float(q_start[i]), float(q_goal[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    if not setup.solve(time_limit_s) or not setup.haveExactSolutionPath():
        return None
    setup.getPathSimplifier().simplifyMax(setup.getSolutionPath())  # to convergence: CPU-load independent
    solution = setup.getSolutionPath()
    waypoints = np.array([[solution.getState(k)[i] for i in range(n)] for k in range(solution.getStateCount())])
    path = densify(waypoints, max_step_rad)
    return path if path_is_valid(is_valid, path) else None
