"""OMPL housekeeping shared by the motion planners: quiet logging and seeding."""

from __future__ import annotations

from functools import cache

from ompl import util as ou


@cache
def quiet() -> None:
    ou.setLogLevel(ou.LOG_NONE)


def seed(value: int) -> None:
    """Seed OMPL's global random number generator (takes effect for samplers created afterwards)."""
    ou.RNG.setSeed(int(value) % (2**31 - 1) + 1)
