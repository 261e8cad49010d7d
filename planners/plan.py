"""The solver's result: skills with concrete arguments, or why there is none."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Step:
    """One skill: the domain action's name and its parameters' values (by parameter name, no '?')."""

    name: str
    args: dict[str, Any]
    pddl: str  # the ground action as the task planner wrote it, e.g. "(pick obj_1 p0 g3 q4 t5)"


@dataclass
class SolveStats:
    task_plans: int = 0  # Fast Downward calls
    task_plans_cached: int = 0  # of them, answered from planners.downward's cache
    task_plan_time_s: float = 0.0
    stream_calls: dict[str, int] = field(default_factory=dict)
    stream_failures: dict[str, int] = field(default_factory=dict)
    stream_time_s: dict[str, float] = field(default_factory=dict)
    rejected_bindings: int = 0  # evaluated plans whose concrete values broke a (collision) condition

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class Plan:
    solved: bool
    steps: tuple[Step, ...]
    solve_time_s: float
    reason: str = ""  # why it is not solved
    stats: SolveStats = field(default_factory=SolveStats)

    @property
    def skills(self) -> list[str]:
        return [s.name for s in self.steps]
