"""Seeded, non-overlapping block placements on the table and inside the goal region.

Initial placements have a random yaw, so each block is bounded by the circle through its corners
(radius = half the footprint diagonal); goal placements are axis-aligned with the region. Sampling is
rejection sampling with a fixed number of tries, so a request that cannot be met raises instead of
looping forever.
"""

from __future__ import annotations

import numpy as np

from mjx_tamp.errors import SceneError

MAX_TRIES = 20_000


def footprint_radius(size_m) -> float:
    """Radius [m] of the circle through the corners of a block's footprint."""
    return 0.5 * float(np.hypot(size_m[0], size_m[1]))


def rect_distance(p_xy: np.ndarray, center_xy, size_xy) -> float:
    """Distance [m] from a point to an axis-aligned rectangle (0 inside)."""
    d = np.abs(np.asarray(p_xy) - np.asarray(center_xy)) - 0.5 * np.asarray(size_xy)
    return float(np.linalg.norm(np.maximum(d, 0.0)))


def check_initial_placements(xy: np.ndarray, radii: np.ndarray, min_gap_m: float) -> None:
    """Raise SceneError when two footprint circles are closer than `min_gap_m`."""
    for i in range(len(xy)):
        for j in range(i + 1, len(xy)):
            gap = float(np.linalg.norm(xy[i] - xy[j])) - radii[i] - radii[j]
            if gap < min_gap_m:
                raise SceneError(
                    f"objects {i} and {j} at {xy[i].tolist()} and {xy[j].tolist()} are {gap:.3f} m apart "
                    f"(edge to edge, yaw-free bound); they need at least {min_gap_m} m: move them apart"
                )


def sample_initial_xy(
    rng: np.random.Generator,
    radii: np.ndarray,
    table_center_xy,
    table_size_xy,
    edge_margin_m: float,
    region_center_xy,
    region_size_xy,
    min_gap_m: float,
) -> np.ndarray:
    """Sample block centres [m] on the table, outside the goal region, `min_gap_m` apart."""
    placed: list[np.ndarray] = []
    for i, r in enumerate(radii):
        half = 0.5 * np.asarray(table_size_xy) - edge_margin_m - r
        if np.any(half <= 0):
            raise SceneError(f"object {i} (radius {r:.3f} m) does not fit on the table with margin {edge_margin_m} m")
        for _ in range(MAX_TRIES):
            p = np.asarray(table_center_xy) + rng.uniform(-half, half)
            if rect_distance(p, region_center_xy, region_size_xy) < r + min_gap_m:
                continue
            if all(np.linalg.norm(p - q) - r - radii[k] >= min_gap_m for k, q in enumerate(placed)):
                placed.append(p)
                break
        else:
            raise SceneError(
                f"could not place object {i} of {len(radii)} on the table {min_gap_m} m from the others "
                f"in {MAX_TRIES} tries: use fewer or smaller objects"
            )
    return np.array(placed)


def sample_region_xy(
    rng: np.random.Generator,
    sizes_m: np.ndarray,
    region_center_xy,
    region_size_xy,
    min_gap_m: float,
) -> np.ndarray:
    """Sample axis-aligned block centres [m] wholly inside the region, `min_gap_m` apart."""
    placed: list[np.ndarray] = []
    for i, size in enumerate(sizes_m):
        half = 0.5 * (np.asarray(region_size_xy) - size[:2])
        if np.any(half < 0):
            raise SceneError(f"object {i} ({size[:2].tolist()} m) is larger than the goal region {list(region_size_xy)} m")
        for _ in range(MAX_TRIES):
            p = np.asarray(region_center_xy) + rng.uniform(-half, half)
            ok = all(
                np.any(np.abs(p - q) >= 0.5 * (size[:2] + sizes_m[k][:2]) + min_gap_m)
                for k, q in enumerate(placed)
            )
            if ok:
                placed.append(p)
                break
        else:
            raise SceneError(
                f"the goal region {list(region_size_xy)} m cannot hold {len(sizes_m)} objects "
                f"{min_gap_m} m apart: use fewer objects or a larger region"
            )
    return np.array(placed)
