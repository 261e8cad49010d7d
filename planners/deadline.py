"""The solver's wall-clock deadline, readable by long-running stream functions.

`solve` runs inside `until(deadline)`; streams call `remaining_s()` to shorten their own time limits
(motion planning) or stop sampling, so one call cannot carry the solver far past its budget.
"""

from __future__ import annotations

import contextvars
import time
from collections.abc import Iterator
from contextlib import contextmanager

_DEADLINE = contextvars.ContextVar("planners_deadline", default=float("inf"))


def remaining_s() -> float:
    """Seconds left before the current deadline (inf outside a solve)."""
    return _DEADLINE.get() - time.perf_counter()


@contextmanager
def until(deadline: float) -> Iterator[None]:
    """Set the deadline (a time.perf_counter() value) for the enclosed code."""
    token = _DEADLINE.set(deadline)
    try:
        yield
    finally:
        _DEADLINE.reset(token)
