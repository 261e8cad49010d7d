"""An adaptive PDDLStream-style solver (after Garrett et al., ICAPS 2020).

Loop until the budget is spent:
1. evaluate every collision test whose inputs are all concrete (tests are cheap: eager);
2. instantiate streams optimistically: each stream instance on concrete inputs that is not exhausted
   offers one more (optimistic) output, and instances on optimistic inputs chain up to `max_depth`;
   tests on optimistic inputs are assumed to pass;
3. let Fast Downward plan with the skills and with one action per optimistic instance, whose cost
   doubles with each failure, so it prefers concrete values and streams that have not failed; an instance
   whose last `dormant_after` calls failed offers nothing until the task planner finds no plan
   without it;
4. call the streams of that plan in order, binding each optimistic output to the concrete value it
   returns; on a failure, record it against the instance (and, in cost, the producers of its
   inputs), and replan;
5. when all succeed, check the plan with the concrete values (collision tests included): done if it
   holds, else replan.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field
from typing import Any

from planners import writer
from planners.downward import find_plan
from planners.logic import Facts, match, simulate
from planners.pddl import Atom, Literal, StreamDecl
from planners.plan import Plan, SolveStats, Step
from planners.problem import Problem, check_problem

DEFAULT_BUDGET_S = 30.0  # the paper's TAMP budget
DEFAULT_MAX_DEPTH = 5  # optimistic values built on at most this many optimistic levels
DEFAULT_DORMANT_AFTER = 1  # failed calls in a row before an instance stops offering outputs
MAX_COST_DOUBLINGS = 6
OPTIMISTIC_PREFIX = "opt-"


@dataclass
class _Instance:
    """A stream on concrete inputs: a generator called lazily, one output per call."""

    decl: StreamDecl
    inputs: tuple[str, ...]
    calls: int = 0
    failures: int = 0
    blamed: int = 0  # failures of calls that consumed this instance's outputs
    failures_in_a_row: int = 0
    exhausted: bool = False
    iterator: Any = None

    @property
    def cost(self) -> int:
        """Doubles with every failure (a halved estimate of the chance to succeed), plus one per
        value already produced (another one is needed less) and per failure downstream of them."""
        return 2 ** min(self.failures, MAX_COST_DOUBLINGS) + (self.calls - self.failures) + self.blamed


@dataclass
class _Optimistic:
    decl: StreamDecl
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    cost: int


@dataclass
class _Search:
    problem: Problem
    deadline: float
    max_depth: int
    stats: SolveStats
    values: dict[str, Any] = field(default_factory=dict)
    facts: Facts = field(default_factory=Facts)
    instances: dict[tuple, _Instance] = field(default_factory=dict)
    producers: dict[str, _Instance] = field(default_factory=dict)  # concrete object -> the instance that made it
    tests_done: set[tuple] = field(default_factory=set)
    names: itertools.count = field(default_factory=itertools.count)
    last_failure: str = "no stream was called"
    domain_pddl: str = ""
    dormant_after: int = 1

    def __post_init__(self):
        self.domain_pddl = writer.render_domain(self.problem.domain, self.problem.streams)
        self.values.update(self.problem.values)
        for atom in self.problem.init:
            self.facts.add(atom)
        self.decls = {s.name: s for s in self.problem.streams}

    # -- streams -----------------------------------------------------------------------------
    def _call(self, decl: StreamDecl, inputs: tuple[str, ...]) -> Any:
        fn = self.problem.stream_fns[decl.name]
        start = time.perf_counter()
        try:
            if decl.is_test:
                return bool(fn(*(self.values[a] for a in inputs)))
            instance = self.instances.setdefault((decl.name, inputs), _Instance(decl, inputs))
            if instance.iterator is None:
                instance.iterator = iter(fn(*(self.values[a] for a in inputs)))
            instance.calls += 1
            try:
                out = next(instance.iterator)
            except StopIteration:
                instance.exhausted = True
                out = None
            if out is None:
                instance.failures += 1
                instance.failures_in_a_row += 1
                self._count(self.stats.stream_failures, decl.name, 1)
            else:
                instance.failures_in_a_row = 0
            return out
        finally:
            self._count(self.stats.stream_calls, decl.name, 1)
            self._count(self.stats.stream_time_s, decl.name, time.perf_counter() - start)

    @staticmethod
    def _count(table: dict, key: str, amount) -> None:
        table[key] = table.get(key, 0) + amount

    def evaluate_tests(self) -> None:
        for decl in self.problem.streams:
            if not decl.is_test:
                continue
            for binding in match(_positive(decl.domain), self.facts):
                inputs = tuple(binding[v] for v in decl.inputs)
                if (decl.name, inputs) in self.tests_done:
                    continue
                self.tests_done.add((decl.name, inputs))
                if self._call(decl, inputs):
                    for atom in decl.certified:
                        self.facts.add(atom.substitute(binding))

    # -- optimistic planning -----------------------------------------------------------------
    def instantiate(self) -> tuple[list[_Optimistic], list[Atom]]:
        """Optimistic stream instances and the test facts assumed on optimistic values."""
        reachable = self.facts.copy()
        depth: dict[str, int] = {}
        optimistic, assumed, seen = [], [], set()
        changed = True
        while changed:
            changed = False
            for decl in self.problem.streams:
                for binding in list(match(_positive(decl.domain), reachable)):
                    inputs = tuple(binding[v] for v in decl.inputs)
                    if (decl.name, inputs) in seen:
                        continue
                    seen.add((decl.name, inputs))
                    level = max((depth.get(a, 0) for a in inputs), default=0)
                    if decl.is_test:
                        if level > 0:
                            assumed += [a.substitute(binding) for a in decl.certified]
                        continue
                    if level >= self.max_depth:
                        continue
                    instance = self.instances.get((decl.name, inputs))
                    if instance is not None and (instance.exhausted or instance.failures_in_a_row >= self.dormant_after):
                        continue
                    outputs = tuple(f"{OPTIMISTIC_PREFIX}{v[1:]}_{next(self.names)}" for v in decl.outputs)
                    binding.update(zip(decl.outputs, outputs))
                    for name in outputs:
                        depth[name] = level + 1
                    for atom in decl.certified:
                        reachable.add(atom.substitute(binding))
                    cost = instance.cost if instance is not None else 1
                    optimistic.append(_Optimistic(decl, inputs, outputs, cost))
                    changed = True
        return optimistic, assumed

    def task_plan(self, optimistic: list[_Optimistic], assumed: list[Atom]):
        domain = self.problem.domain
        init = list(self.facts.atoms()) + assumed
        costs = []
        objects = set(self.values)
        for inst in optimistic:
            args = inst.inputs + inst.outputs
            init.append(Atom(writer.instance_pred(inst.decl), args))
            costs.append((Atom(writer.cost_function(inst.decl), args), inst.cost))
            objects.update(inst.outputs)
        objects -= set(writer.stream_constants(self.problem.streams))
        problem_pddl = writer.render_problem(domain, objects, init, costs, self.problem.goal)
        result = find_plan(self.domain_pddl, problem_pddl, timeout_s=self.deadline - time.perf_counter())
        self.stats.task_plans += 1
        self.stats.task_plan_time_s += result.time_s
        return result

    def _blame_producers(self, inputs: tuple[str, ...]) -> None:
        """A failure also raises the cost of the instances that produced the failing call's inputs:
        a sampled value whose consumers fail is a poor value to keep building on."""
        for producer in {id(p): p for p in (self.producers.get(a) for a in inputs) if p is not None}.values():
            producer.blamed += 1

    def wake(self) -> bool:
        """Let instances that failed offer outputs again; False when none was dormant."""
        dormant = [i for i in self.instances.values() if not i.exhausted and i.failures_in_a_row >= self.dormant_after]
        for instance in dormant:
            instance.failures_in_a_row = 0
        return bool(dormant)

    # -- binding -----------------------------------------------------------------------------
    def bind(self, stream_steps) -> dict[str, str] | None:
        """Call the plan's streams in order; the optimistic -> concrete names, or None on a failure."""
        binding: dict[str, str] = {}
        for name, args in stream_steps:
            if time.perf_counter() >= self.deadline:
                self.last_failure = "budget spent while evaluating streams"
                return None
            decl = self.decls[name[len(writer.STREAM_ACTION_PREFIX):]]
            n_in = len(decl.inputs)
            inputs = tuple(binding.get(a, a) for a in args[:n_in])
            out = self._call(decl, inputs)
            if out is None:
                self.last_failure = f"stream {decl.name} failed on {' '.join(inputs)}"
                self._blame_producers(inputs)
                return None
            if len(out) != len(decl.outputs):
                raise ValueError(f"stream {decl.name} returned {len(out)} values for outputs {decl.outputs}")
            concrete = {}
            for var, opt_name, value in zip(decl.outputs, args[n_in:], out):
                real = f"{var[1:]}_{next(self.names)}"
                self.values[real] = value
                self.producers[real] = self.instances[(decl.name, inputs)]
                binding[opt_name] = real
                concrete[var] = real
            sub = dict(zip(decl.inputs, inputs)) | concrete
            for atom in decl.certified:
                self.facts.add(atom.substitute(sub))
        return binding


def solve(
    problem: Problem,
    budget_s: float = DEFAULT_BUDGET_S,
    max_depth: int = DEFAULT_MAX_DEPTH,
    dormant_after: int = DEFAULT_DORMANT_AFTER,
) -> Plan:
    """Solve within `budget_s` [s] of wall-clock time; the Plan says solved or why not."""
    check_problem(problem)
    start = time.perf_counter()
    stats = SolveStats()
    search = _Search(problem, start + budget_s, max_depth, stats, dormant_after=dormant_after)

    def not_solved(reason: str) -> Plan:
        return Plan(False, (), time.perf_counter() - start, reason, stats)

    while time.perf_counter() < search.deadline:
        search.evaluate_tests()
        optimistic, assumed = search.instantiate()
        result = search.task_plan(optimistic, assumed)
        if result.status == "unsolvable":
            if search.wake():
                continue
            return not_solved("no task plan exists, even with optimistic stream outputs")
        if result.status == "error":
            return not_solved(f"task planner error: {result.message}")
        if not result.solved:
            break
        stream_steps = [s for s in result.steps if s[0].startswith(writer.STREAM_ACTION_PREFIX)]
        skill_steps = [s for s in result.steps if not s[0].startswith(writer.STREAM_ACTION_PREFIX)]
        binding = search.bind(stream_steps)
        if binding is None:
            continue
        search.evaluate_tests()
        ground = [(name, tuple(binding.get(a, a) for a in args)) for name, args in skill_steps]
        failure = simulate(problem.domain, search.facts, ground, problem.goal)
        if failure is None:
            steps = tuple(_step(problem, search.values, name, args) for name, args in ground)
            return Plan(True, steps, time.perf_counter() - start, "", stats)
        stats.rejected_bindings += 1
        search.last_failure = f"concrete plan rejected: {failure}"
    return not_solved(f"not solved within budget ({budget_s:g} s); last failure: {search.last_failure}")


def _positive(atoms) -> list[Literal]:
    return [Literal(a) for a in atoms]


def _step(problem: Problem, values: dict[str, Any], name: str, args: tuple[str, ...]) -> Step:
    action = problem.domain.action_by_name[name]
    return Step(
        name=name,
        args={p[1:]: values[a] for p, a in zip(action.params, args)},
        pddl=f"({' '.join((name, *args))})",
    )
