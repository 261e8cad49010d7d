"""Ground an optimistic task for the search: STRIPS actions with costs over fluent atoms, derived atoms
with their rules, pruned by relaxed reachability (what Fast Downward's translator does, for the PDDL
subset of planners.pddl, in-process, on the bindings the solver has matched already).

Predicates fall into three kinds: fluent (some action adds or deletes it), derived (an axiom's head)
and static (everything else: given, certified by streams, or by tests). Static literals are decided
while grounding; fluent and derived ones become the task's conditions. Test predicates the domain
only uses negated (`inverted`) are known by their failures: `(not (P x))` holds exactly when the test
P(x) failed (a test not run, as on optimistic values, is assumed to pass). Axiom bodies may use
static literals and positive fluent ones (one layer of derived predicates).

One `Grounder` serves every task of a solve: the tasks grow from call to call, and it keeps each
ground action's conditions and effects, which depend only on its arguments.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

from mjx_tamp.errors import PlanningError
from planners.deadline import check
from planners.logic import Facts, match
from planners.pddl import EQUALITY, Action, Atom, Domain, Literal

FAILED_PREFIX = "failed-"  # an inverted test P(x) that failed, as a fact to match axiom bodies on


@dataclass(frozen=True)
class GroundAction:
    name: str
    args: tuple[str, ...]
    pre: tuple[tuple[Atom, bool], ...]  # fluent or derived atoms and the truth each must have
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]  # atoms made false (none of them also added)


@dataclass(frozen=True)
class GroundAxiom:
    head: Atom
    body: tuple[Atom, ...]  # fluent atoms that must all hold


@dataclass(frozen=True)
class GroundTask:
    """The relaxed-reachable part of a task. Conditions and effects on atoms outside `fluents` and
    `derived` are left in the actions: a negated one always holds, and a deleted one is never true."""

    fluents: tuple[Atom, ...]  # reachable fluent atoms, in order of first appearance
    derived: tuple[Atom, ...]  # derived atoms that some rule may make true
    init: frozenset[Atom]  # fluent atoms true initially (derived atoms start false)
    goal: tuple[tuple[Atom, bool], ...]
    actions: tuple[GroundAction, ...]
    costs: tuple[int, ...]  # of each action
    axioms: tuple[GroundAxiom, ...]
    reachable: bool  # False: some goal atom is not even relaxed-reachable (no plan exists)


def check_groundable(domain: Domain) -> None:
    """Raise a PlanningError when an axiom body uses a construct the grounder does not support."""
    fluent = fluent_predicates(domain)
    for axiom in domain.axioms:
        for literal in axiom.body:
            pred = literal.atom.pred
            if pred in domain.derived:
                raise PlanningError(f"derived predicate {axiom.head.pred} uses derived predicate {pred}: "
                                    "only one layer of derived predicates is supported")
            if pred in fluent and not literal.positive:
                raise PlanningError(f"derived predicate {axiom.head.pred} uses the negated fluent {pred}: "
                                    "axiom bodies may use fluents only positively")


def fluent_predicates(domain: Domain) -> frozenset[str]:
    return frozenset(a.pred for action in domain.actions for a in (*action.add, *action.delete))


@dataclass(frozen=True)
class _Schema:
    """A ground action's part that depends only on its arguments, and its static tests on facts."""

    action: GroundAction | None  # None: its preconditions contradict, or an equality fails
    tests: tuple[tuple[Atom, bool], ...]  # static atoms and the truth each must have


class Grounder:
    def __init__(self, domain: Domain, inverted: frozenset[str]):
        check_groundable(domain)
        self.domain, self.inverted = domain, inverted
        self.fluent = fluent_predicates(domain)
        self.dynamic = self.fluent | domain.derived
        self._schemas: dict[tuple[str, tuple[str, ...]], _Schema] = {}
        # predicates that axiom bodies match on (inverted tests through their failures)
        self._axiom_preds = {(FAILED_PREFIX if l.atom.pred in inverted else "") + l.atom.pred
                             for ax in domain.axioms for l in ax.body if l.atom.pred != EQUALITY}

    def ground(self, facts: Facts, failed: Iterable[Atom], bindings: Callable[[Action], Iterable[dict[str, str]]],
               cost: Callable[[Action, tuple[str, ...]], int], goal: Iterable[Literal]) -> GroundTask:
        """The task from `facts` (static facts and the initial fluent atoms), the `failed` inverted tests,
        each action's `bindings` of its static positive preconditions, and each ground action's `cost`.
        Raises planners.deadline.BudgetSpent when the solver's deadline passes meanwhile."""
        failed_in_order = list(failed)  # the order steers the search; sets iterate by string hashes
        failed = set(failed_in_order)
        actions, costs = [], []
        for action in self.domain.actions:
            for binding in bindings(action):
                check()
                args = tuple(binding[p] for p in action.params)
                schema = self._schema(action, args)
                if schema.action is not None and all(self._holds(a, positive, facts, failed) for a, positive in schema.tests):
                    actions.append(schema.action)
                    costs.append(cost(action, args))
        init = [a for a in facts.atoms() if a.pred in self.fluent]
        axioms = self._axioms(facts, failed_in_order, [*init, *(a for action in actions for a in action.add)])
        goal = list(goal)
        static_goal = all(self._holds(l.atom, l.positive, facts, failed) for l in goal if l.atom.pred not in self.dynamic)
        task = _prune(init, actions, costs, axioms, [(l.atom, l.positive) for l in goal if l.atom.pred in self.dynamic])
        return task if static_goal else replace(task, reachable=False)

    def _holds(self, atom: Atom, positive: bool, facts: Facts, failed: set[Atom]) -> bool:
        """A static literal's truth."""
        if atom.pred == EQUALITY:
            return (atom.args[0] == atom.args[1]) == positive
        if atom.pred in self.inverted:  # used only negated
            return atom in failed
        return (atom in facts) == positive

    def _schema(self, action: Action, args: tuple[str, ...]) -> _Schema:
        key = (action.name, args)
        if key not in self._schemas:
            binding = dict(zip(action.params, args))
            pre: dict[Atom, bool] = {}
            tests = []
            possible = True
            for literal in action.precondition:
                atom = literal.atom.substitute(binding)
                if atom.pred in self.dynamic:
                    possible &= pre.setdefault(atom, literal.positive) == literal.positive
                elif atom.pred == EQUALITY:
                    possible &= (atom.args[0] == atom.args[1]) == literal.positive
                elif not literal.positive or atom.pred in self.inverted:
                    tests.append((atom, literal.positive))  # positive static ones hold: the bindings match them
            add = tuple(dict.fromkeys(a.substitute(binding) for a in action.add))
            delete = tuple(a for a in dict.fromkeys(d.substitute(binding) for d in action.delete) if a not in add)
            ground = GroundAction(action.name, args, tuple(pre.items()), add, delete) if possible else None
            self._schemas[key] = _Schema(ground, tuple(tests))
        return self._schemas[key]

    def _axioms(self, facts: Facts, failed: list[Atom], fluents: list[Atom]) -> list[GroundAxiom]:
        """Every rule on the facts and on `fluents` (the atoms that may ever hold)."""
        universe = Facts(a for a in facts.atoms() if a.pred in self._axiom_preds and a.pred not in self.fluent)
        for atom in failed:
            universe.add(Atom(FAILED_PREFIX + atom.pred, atom.args))
        for atom in fluents:
            universe.add(atom)
        out: dict[tuple[Atom, tuple[Atom, ...]], GroundAxiom] = {}
        for axiom in self.domain.axioms:
            body = [Literal(Atom(FAILED_PREFIX + l.atom.pred, l.atom.args)) if l.atom.pred in self.inverted else l
                    for l in axiom.body]
            for binding in match(body, universe):
                check()
                head = axiom.head.substitute(binding)
                conditions = tuple(dict.fromkeys(l.atom.substitute(binding) for l in axiom.body if l.atom.pred in self.fluent))
                out.setdefault((head, conditions), GroundAxiom(head, conditions))
        return list(out.values())


def _prune(init, actions, costs, axioms, goal) -> GroundTask:
    """Keep what relaxed reachability (deletes and negative conditions ignored) can reach from `init`.
    Raises planners.deadline.BudgetSpent when the solver's deadline passes meanwhile."""
    missing = []  # per rule (actions, then axioms): positive conditions not yet reached
    waiting = defaultdict(list)  # atom -> rules that wait for it
    rules = [(a.pre, a.add) for a in actions] + [(tuple((b, True) for b in ax.body), (ax.head,)) for ax in axioms]
    ready = []
    for i, (pre, _) in enumerate(rules):
        check()
        needs = [a for a, positive in pre if positive]
        missing.append(len(needs))
        for atom in needs:
            waiting[atom].append(i)
        if not needs:
            ready.append(i)
    reached, fired, queue = set(), set(), list(init)
    while queue or ready:
        if ready:
            i = ready.pop()
            fired.add(i)
            queue.extend(rules[i][1])
            continue
        atom = queue.pop()
        if atom in reached:
            continue
        reached.add(atom)
        check()
        for i in waiting.get(atom, ()):
            missing[i] -= 1
            if missing[i] == 0:
                ready.append(i)
    kept = [i for i in range(len(actions)) if i in fired]
    kept_axioms = [ax for j, ax in enumerate(axioms) if len(actions) + j in fired]
    fluents = tuple(dict.fromkeys([*init, *(a for i in kept for a in actions[i].add)]))
    derived = tuple(dict.fromkeys(ax.head for ax in kept_axioms))
    reachable = all(a in reached for a, positive in goal if positive)
    goal = tuple((a, positive) for a, positive in goal if positive or a in reached)
    return GroundTask(fluents, derived, frozenset(init), goal, tuple(actions[i] for i in kept),
                      tuple(costs[i] for i in kept), tuple(kept_axioms), reachable)
