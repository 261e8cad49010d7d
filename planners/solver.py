"""An adaptive PDDLStream-style solver (after Garrett et al., ICAPS 2020).

Loop until the budget is spent:
1. evaluate every test (collision, reach) whose inputs are all concrete (tests are cheap: eager);
   the task planner sees only the failures of those the domain uses negated (see
   planners.grounding), and a stream whose domain needs a test's fact is offered only where it passed;
2. instantiate streams optimistically: each stream instance on concrete inputs offers one optimistic
   output while it may be needed, and instances on optimistic inputs chain up to `max_depth`; tests
   on optimistic inputs are assumed to pass. An instance offers nothing while its last
   `dormant_after` calls failed, nor while none of its values has yet been found wanting (a
   consumer failed on it), until the task planner finds no plan without it;
3. ground the task over concrete and optimistic facts (planners.grounding) and let Fast Downward's
   search plan on it; a ground action costs its own cost plus the costs of the optimistic instances
   that made its arguments (not of those they were built on: each level would pay for the ones below
   again), and an instance's cost doubles with each failure, so plans prefer concrete values and
   streams that have not failed. An instance on one optimistic input is priced likewise by the
   stream's calls on its other inputs with any value for that one (an arm that reached no placement
   from a base in 6 tries makes the next placement from there cost 64, so the planner moves the base);
4. call the streams the plan depends on, in order, binding each optimistic output to the concrete
   value returned; on a failure, record it against the instance (and, in cost, against the
   producers of its inputs), and replan;
5. when all succeed, check the plan with the concrete values (collision tests included): done if it
   holds, else blame the producers of the values in the violated condition and replan.
With `give_up_after` = N, an instance whose first N calls all failed counts as exhausted (off by
default): a sampler that has never produced a value in N tries (a block no base can push anywhere)
otherwise keeps the loop calling the task planner until the budget is spent.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field, replace
from typing import Any

from mjx_tamp.errors import PlanningError
from planners.deadline import BudgetSpent, check, until
from planners.downward import find_plan
from planners.grounding import Grounder
from planners.logic import Facts, match, simulate
from planners.pddl import Atom, Domain, Literal, StreamDecl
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

    def offers_more(self, dormant_after: int) -> bool:
        """Whether to offer another optimistic output: not exhausted, not dormant after failures,
        and every value produced so far has had a consumer fail (else there is no need for more)."""
        successes = self.calls - self.failures
        return not self.exhausted and self.failures_in_a_row < dormant_after and self.blamed >= successes

    @property
    def cost(self) -> int:
        """Doubles with every failure (a halved estimate of the chance to succeed), plus one per
        value already produced (another one is needed less) and per failure downstream of them."""
        return 2 ** min(self.failures, MAX_COST_DOUBLINGS) + (self.calls - self.failures) + self.blamed


@dataclass(frozen=True)
class _Optimistic:
    """An optimistic stream instance; `ancestors` indexes it and every instance it depends on."""

    decl: StreamDecl
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    cost: int
    ancestors: frozenset[int]


@dataclass
class _OptimisticTask:
    facts: Facts  # concrete and optimistic
    instances: list[_Optimistic]
    producer: dict[str, int]  # optimistic object -> index of its instance


@dataclass
class _Search:
    problem: Problem
    deadline: float
    max_depth: int
    dormant_after: int
    stats: SolveStats
    give_up_after: int | None = None
    values: dict[str, Any] = field(default_factory=dict)
    facts: Facts = field(default_factory=Facts)
    instances: dict[tuple, _Instance] = field(default_factory=dict)
    producers: dict[str, _Instance] = field(default_factory=dict)  # concrete object -> the instance that made it
    tests_done: set[tuple] = field(default_factory=set)
    names: itertools.count = field(default_factory=itertools.count)
    # (stream, inputs with one None for any value) -> [calls, successes] of the instances that match
    partial_inputs: dict[tuple, list[int]] = field(default_factory=dict)
    # optimistic outputs keep their names from one task to the next (the grounder reuses its work on them)
    optimistic_names: dict[tuple, tuple[str, ...]] = field(default_factory=dict)
    last_failure: str = "no stream was called"

    def __post_init__(self):
        self.inverted = _negated_only_tests(self.problem)
        self.failed_tests: list[Atom] = []  # inverted tests that failed
        self.grounder = Grounder(self.problem.domain, self.inverted)
        # tests of inverted predicates are assumed to pass on optimistic values: nothing to list
        self.optimistic_streams = [d for d in self.problem.streams
                                   if not (d.is_test and {a.pred for a in d.certified} <= self.inverted)]
        self.values.update(self.problem.values)
        for atom in self.problem.init:
            self.facts.add(atom)
        self.action_keys = _static_preconditions(self.problem.domain)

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
                _count(self.stats.stream_failures, decl.name, 1)
                if self.give_up_after is not None and instance.failures == instance.calls >= self.give_up_after:
                    instance.exhausted = True
            else:
                instance.failures_in_a_row = 0
            self._count_partial_inputs(decl, inputs, succeeded=out is not None)
            return out
        finally:
            _count(self.stats.stream_calls, decl.name, 1)
            _count(self.stats.stream_time_s, decl.name, time.perf_counter() - start)

    def _count_partial_inputs(self, decl: StreamDecl, inputs: tuple[str, ...], succeeded: bool) -> None:
        """Count the call under each of its inputs replaced by None (any value)."""
        for k in range(len(inputs)):
            counts = self.partial_inputs.setdefault((decl.name, _any_value_at(inputs, k)), [0, 0])
            counts[0] += 1
            counts[1] += succeeded

    def _untried_cost(self, decl: StreamDecl, inputs: tuple[str, ...], optimistic) -> int:
        """The cost of an instance not yet called. With exactly one input in `optimistic`:
        2 ** (failures // (successes + 1)) over the stream's calls on the other inputs with any
        value for that one. Else 1: with concrete inputs only, there is no new value to price;
        with several optimistic ones, failures with other values of them are no evidence against
        the concrete ones."""
        optimistic_at = [k for k, a in enumerate(inputs) if a in optimistic]
        if len(optimistic_at) != 1:
            return 1
        calls, successes = self.partial_inputs.get((decl.name, _any_value_at(inputs, optimistic_at[0])), (0, 0))
        return 2 ** min((calls - successes) // (successes + 1), MAX_COST_DOUBLINGS)

    def evaluate_tests(self) -> None:
        for decl in self.problem.streams:
            if not decl.is_test:
                continue
            for binding in list(match(_positive(decl.domain), self.facts)):
                check()
                inputs = tuple(binding[v] for v in decl.inputs)
                if (decl.name, inputs) in self.tests_done:
                    continue
                self.tests_done.add((decl.name, inputs))
                passed = self._call(decl, inputs)
                for atom in decl.certified:
                    ground = atom.substitute(binding)
                    if passed:
                        self.facts.add(ground)
                    elif ground.pred in self.inverted:
                        self.failed_tests.append(ground)

    # -- optimistic planning -----------------------------------------------------------------
    def instantiate(self) -> _OptimisticTask:
        task = _OptimisticTask(self.facts.copy(), [], {})
        depth: dict[str, int] = {}
        seen = set()
        # A stream is matched again only when a fact of a predicate of its domain was added since
        # its last match (else every binding is in `seen`): `added` counts facts added, `last_added`
        # is that count at the latest addition per predicate, `matched_at` the count at each match.
        added, last_added, matched_at = 0, {}, {}

        def certify(atoms, binding) -> None:
            nonlocal added
            for atom in atoms:
                if task.facts.add(atom.substitute(binding)):
                    added += 1
                    last_added[atom.pred] = added

        changed = True
        while changed:
            changed = False
            for k, decl in enumerate(self.optimistic_streams):
                if k in matched_at and all(last_added.get(a.pred, 0) <= matched_at[k] for a in decl.domain):
                    continue
                matched_at[k] = added
                for binding in list(match(_positive(decl.domain), task.facts)):
                    check()
                    inputs = tuple(binding[v] for v in decl.inputs)
                    if (decl.name, inputs) in seen:
                        continue
                    seen.add((decl.name, inputs))
                    level = max((depth.get(a, 0) for a in inputs), default=0)
                    if decl.is_test:  # assumed to pass on optimistic inputs (later streams may need it)
                        if level > 0:
                            certify([a for a in decl.certified if a.pred not in self.inverted], binding)
                            changed = True
                        continue
                    if level >= self.max_depth:
                        continue
                    instance = self.instances.get((decl.name, inputs))
                    if instance is not None and not instance.offers_more(self.dormant_after):
                        continue
                    index = len(task.instances)
                    outputs = self.optimistic_names.setdefault(
                        (decl.name, inputs), tuple(f"{OPTIMISTIC_PREFIX}{v[1:]}_{next(self.names)}" for v in decl.outputs))
                    ancestors = frozenset({index}).union(*(task.instances[task.producer[a]].ancestors for a in inputs if a in task.producer))
                    cost = instance.cost if instance else self._untried_cost(decl, inputs, task.producer)
                    task.instances.append(_Optimistic(decl, inputs, outputs, cost, ancestors))
                    binding.update(zip(decl.outputs, outputs))
                    for name in outputs:
                        depth[name] = level + 1
                        task.producer[name] = index
                    certify(decl.certified, binding)
                    changed = True
        return task

    def task_plan(self, task: _OptimisticTask):
        facts = task.facts  # the task's own copy

        def cost(action, args):
            made_by = {task.producer[a] for a in args if a in task.producer}
            return action.cost + sum(task.instances[i].cost for i in made_by)

        ground_task = self.grounder.ground(facts, self.failed_tests, lambda action: match(self.action_keys[action.name], facts),
                                           cost, self.problem.goal)
        # every ground action's arguments are in the facts (its static preconditions bind them)
        alias = _canonical_names([*(a for a in facts.atoms() if a.pred not in self.inverted), *self.failed_tests],
                                 keep=self.problem.values)
        result = find_plan(ground_task, timeout_s=self.deadline - time.perf_counter(), rename=alias)
        self.stats.task_plans += 1
        self.stats.task_plans_cached += result.cached
        self.stats.task_plan_time_s += result.time_s
        original = {v: k for k, v in alias.items()}
        return replace(result, steps=tuple((name, tuple(original.get(a, a) for a in args)) for name, args in result.steps))

    # -- binding -----------------------------------------------------------------------------
    def bind(self, task: _OptimisticTask, steps) -> dict[str, str] | None:
        """Call the streams `steps` depend on, producers first; the optimistic -> concrete names,
        or None on a failure."""
        needed = frozenset().union(*(task.instances[task.producer[a]].ancestors for _, args in steps for a in args if a in task.producer))
        binding: dict[str, str] = {}
        for index in sorted(needed):
            if time.perf_counter() >= self.deadline:
                self.last_failure = "budget spent while evaluating streams"
                return None
            opt = task.instances[index]
            decl = opt.decl
            inputs = tuple(binding.get(a, a) for a in opt.inputs)
            out = self._call(decl, inputs)
            if out is None:
                self.last_failure = f"stream {decl.name} failed on {' '.join(inputs)}"
                self._blame_producers(inputs)
                return None
            if len(out) != len(decl.outputs):
                raise PlanningError(f"stream {decl.name} returned {len(out)} values for its outputs {decl.outputs}")
            concrete = {}
            for var, opt_name, value in zip(decl.outputs, opt.outputs, out):
                real = f"{var[1:]}_{next(self.names)}"
                self.values[real] = value
                self.producers[real] = self.instances[(decl.name, inputs)]
                binding[opt_name] = real
                concrete[var] = real
            sub = dict(zip(decl.inputs, inputs)) | concrete
            for atom in decl.certified:
                self.facts.add(atom.substitute(sub))
        return binding

    def _blame_producers(self, inputs: tuple[str, ...]) -> None:
        """A failure also raises the cost of the instances that produced the failing call's inputs:
        a sampled value whose consumers fail is a poor value to keep building on, and they may
        offer another."""
        for producer in {id(p): p for p in (self.producers.get(a) for a in inputs) if p is not None}.values():
            producer.blamed += 1

    def wake(self) -> bool:
        """Let instances that held back offer outputs again; False when none did."""
        dormant = [i for i in self.instances.values() if not i.exhausted and not i.offers_more(self.dormant_after)]
        for instance in dormant:
            instance.failures_in_a_row = 0
            instance.blamed = max(instance.blamed, instance.calls - instance.failures)
        return bool(dormant)


def _any_value_at(inputs: tuple[str, ...], k: int) -> tuple[str | None, ...]:
    return (*inputs[:k], None, *inputs[k + 1:])


def _canonical_names(atoms: list[Atom], keep) -> dict[str, str]:
    """Stream-made object -> `v-<i>`, numbered in order of first appearance in `atoms` (the facts).

    Solver counters give the same optimistic task other names from one problem to the next; named
    by position it is the same text, so planners.downward answers it from its cache (78 % of the
    calls of 60 one-block problems, against 46 % under the counters' names)."""
    alias: dict[str, str] = {}
    taken = set(keep)
    for name in (arg for atom in atoms for arg in atom.args):
        if name in alias or name in keep:
            continue
        index = len(alias)
        while f"v-{index}" in taken:
            index += 1
        alias[name] = f"v-{index}"
        taken.add(alias[name])
    return alias


def solve(
    problem: Problem,
    budget_s: float = DEFAULT_BUDGET_S,
    max_depth: int = DEFAULT_MAX_DEPTH,
    dormant_after: int = DEFAULT_DORMANT_AFTER,
    give_up_after: int | None = None,
) -> Plan:
    """Solve within `budget_s` [s] of wall-clock time; the Plan says solved or why not."""
    check_problem(problem)
    if give_up_after is not None and give_up_after < 1:
        raise PlanningError(f"give_up_after must be >= 1 (or None: never), got {give_up_after}")
    start = time.perf_counter()
    stats = SolveStats()
    search = _Search(problem, start + budget_s, max_depth, dormant_after, stats, give_up_after=give_up_after)
    with until(search.deadline):
        return _loop(search, start, budget_s)


def _loop(search: _Search, start: float, budget_s: float) -> Plan:
    problem, stats = search.problem, search.stats

    def not_solved(reason: str) -> Plan:
        return Plan(False, (), time.perf_counter() - start, reason, stats)

    try:
        while time.perf_counter() < search.deadline:
            search.evaluate_tests()
            task = search.instantiate()
            result = search.task_plan(task)
            if result.status == "unsolvable":
                if search.wake():
                    continue
                return not_solved("no task plan exists, even with optimistic stream outputs")
            if result.status == "error":
                return not_solved(f"task planner error: {result.message}")
            if not result.solved:
                break
            binding = search.bind(task, result.steps)
            if binding is None:
                continue
            search.evaluate_tests()
            ground = [(name, tuple(binding.get(a, a) for a in args)) for name, args in result.steps]
            violation = simulate(problem.domain, search.facts, ground, problem.goal)
            if violation is None:
                steps = tuple(_step(problem, search.values, name, args) for name, args in ground)
                return Plan(True, steps, time.perf_counter() - start, "", stats)
            stats.rejected_bindings += 1
            search.last_failure = f"concrete plan rejected: {violation.message}"
            # e.g. a push goal that collides with a block placed earlier in the plan: both are to blame
            search._blame_producers((*violation.literal.atom.args, *violation.because_of))
    except BudgetSpent:  # in the solver's own loops (planners.deadline.check)
        pass
    return not_solved(f"not solved within budget ({budget_s:g} s); last failure: {search.last_failure}")


def _static_preconditions(domain: Domain) -> dict[str, list[Literal]]:
    """Each action's positive preconditions on predicates that no action changes and no axiom
    derives; they must bind all its parameters (the ground actions and their costs come from them)."""
    changing = {a.pred for action in domain.actions for a in action.add + action.delete} | set(domain.derived)
    keys = {}
    for action in domain.actions:
        static = [l for l in action.precondition if l.positive and l.atom.pred not in changing]
        unbound = set(action.params) - {a for l in static for a in l.atom.args}
        if unbound:
            raise PlanningError(
                f"action {action.name}: parameters {sorted(unbound)} appear in no static precondition "
                "(one certified by a stream or given initially): add one that binds them"
            )
        keys[action.name] = static
    return keys


def _negated_only_tests(problem: Problem) -> frozenset[str]:
    """Predicates certified only by tests and used only negated in the domain (a stream's domain
    uses its predicates positively)."""
    certified_by = {}
    for decl in problem.streams:
        for atom in decl.certified:
            certified_by.setdefault(atom.pred, set()).add(decl.is_test)
    literals = [l for a in problem.domain.actions for l in a.precondition] + [l for ax in problem.domain.axioms for l in ax.body]
    used_positive = {l.atom.pred for l in literals if l.positive} | {a.pred for d in problem.streams for a in d.domain}
    return frozenset(p for p, kinds in certified_by.items() if kinds == {True} and p not in used_positive)


def _count(table: dict, key: str, amount) -> None:
    table[key] = table.get(key, 0) + amount


def _positive(atoms) -> list[Literal]:
    return [Literal(a) for a in atoms]


def _step(problem: Problem, values: dict[str, Any], name: str, args: tuple[str, ...]) -> Step:
    action = problem.domain.action_by_name[name]
    return Step(
        name=name,
        args={p[1:]: values[a] for p, a in zip(action.params, args)},
        pddl=f"({' '.join((name, *args))})",
    )
