"""Joint-space motion planning: straight line when free, else OMPL RRT-Connect and shortcuts.

`plan_joint_path(is_valid, q_start, q_goal, lower, upper, ...)` returns a dense collision-checked path
(rows are configurations, consecutive rows at most `max_step_rad` apart in every joint) or None.

RRT-Connect's waypoints are shortened greedily (from each kept waypoint, straight to the farthest
later one that is free), a deterministic shortcut that needs no random restarts: OMPL's simplifyMax
run to convergence made 87 % of the collision checks of a one-block TAMP problem.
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


def path_is_valid(is_valid: Callable[[np.ndarray], bool], path: np.ndarray) -> bool:
    """Every row valid; rows are checked coarse to fine (bisection order), so a blocked path fails early."""
    return all(is_valid(path[k]) for k in _bisection_order(len(path)))


def _bisection_order(n: int) -> list[int]:
    """0 .. n-1, the ends first, then midpoints of ever finer halvings."""
    order, seen, spans = [0, n - 1] if n > 1 else [0], {0, n - 1}, [(0, n - 1)]
    while spans:
        finer = []
        for a, b in spans:
            if b - a > 1:
                m = (a + b) // 2
                if m not in seen:
                    seen.add(m)
                    order.append(m)
                finer += [(a, m), (m, b)]
        spans = finer
    return order


def shortcut(is_valid: Callable[[np.ndarray], bool], waypoints: np.ndarray, max_step: float) -> np.ndarray | None:
    """Dense path through a subset of `waypoints`: from each kept one, straight to the farthest later
    waypoint whose segment is free. None when even consecutive waypoints are not joined freely."""
    parts, i, last = [], 0, len(waypoints) - 1
    while i < last:
        for j in range(last, i, -1):
            segment = interpolate(waypoints[i], waypoints[j], max_step)
            if path_is_valid(is_valid, segment):
                break
        else:
            return None
        parts.append(segment[:-1])
        i = j
    return np.vstack(parts + [waypoints[-1:]])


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
    solution = setup.getSolutionPath()
    waypoints = np.array([[solution.getState(k)[i] for i in range(n)] for k in range(solution.getStateCount())])
    return shortcut(is_valid, waypoints, max_step_rad)
