"""The solver's wall-clock deadline, readable by long-running stream functions.

`solve` runs inside `until(deadline)`; streams call `remaining_s()` to shorten their own time limits
(motion planning) or stop sampling, and the solver's own long loops (stream instantiation, grounding,
writing the SAS text) call `check()`, so that no step carries the solver far past its budget.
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


class BudgetSpent(Exception):
    """The current deadline passed (raised by `check`; `solve` stops on it)."""


def check() -> None:
    """Raise BudgetSpent once the current deadline has passed."""
    if remaining_s() <= 0:
        raise BudgetSpent


@contextmanager
def until(deadline: float) -> Iterator[None]:
    """Set the deadline (a time.perf_counter() value) for the enclosed code."""
    token = _DEADLINE.set(deadline)
    try:
        yield
    finally:
        _DEADLINE.reset(token)
