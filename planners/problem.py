"""A PDDLStream-style problem: domain, stream declarations with their functions, initial facts, goal."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from mjx_tamp.errors import PlanningError
from planners.pddl import EQUALITY, Atom, Domain, Literal, StreamDecl, check_streams

# A non-test stream function maps input values to an iterator of output tuples; an item None means
# "this call failed" (the solver may call again), the end of the iterator means "no more outputs".
# A test stream function maps input values to a bool. Every call must return in well under a second.
StreamFn = Callable[..., Iterator[tuple | None] | bool]


@dataclass(frozen=True)
class Problem:
    domain: Domain
    streams: tuple[StreamDecl, ...]
    stream_fns: Mapping[str, StreamFn]
    values: Mapping[str, Any]  # initial objects: PDDL name -> Python value
    init: tuple[Atom, ...]
    goal: tuple[Literal, ...]
    context: Any = field(default=None, compare=False)  # what built the problem (e.g. the robot world)

    def __post_init__(self):
        check_problem(self)


def check_problem(problem: Problem) -> None:
    """Raise PlanningError, saying what to fix, when the problem is malformed."""
    check_streams(problem.domain, problem.streams)
    missing = [s.name for s in problem.streams if s.name not in problem.stream_fns]
    if missing:
        raise PlanningError(f"streams {missing} are declared but have no function: add them to stream_fns")
    if not problem.goal:
        raise PlanningError("the goal is empty: give at least one goal literal")
    for atom in problem.init:
        _check_ground(problem, atom, "initial fact")
        if atom.pred in problem.domain.derived:
            raise PlanningError(f"initial fact {atom} sets a derived predicate: remove it")
    for literal in problem.goal:
        _check_ground(problem, literal.atom, "goal")


def _check_ground(problem: Problem, atom: Atom, where: str) -> None:
    arity = 2 if atom.pred == EQUALITY else problem.domain.predicates.get(atom.pred)
    if arity is None:
        raise PlanningError(f"{where} {atom}: predicate {atom.pred!r} is not in the domain")
    if arity != len(atom.args):
        raise PlanningError(f"{where} {atom}: {len(atom.args)} arguments, the domain declares {arity}")
    unknown = [a for a in atom.args if a not in problem.values]
    if unknown:
        raise PlanningError(f"{where} {atom}: objects {unknown} have no value in problem.values")
