"""Ground facts, conjunctive matching, derived predicates and plan simulation for the PDDL subset."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Collection, Iterable, Iterator
from dataclasses import dataclass

from planners.pddl import EQUALITY, Atom, Domain, Literal


class Facts:
    """A set of ground atoms indexed by predicate and by (predicate, position, value), iterated in
    insertion order (dicts, not sets: the order of string hashes changes with every interpreter, and
    matching order steers the search)."""

    def __init__(self, atoms: Iterable[Atom] = ()):
        self._by_pred: dict[str, dict[tuple[str, ...], None]] = defaultdict(dict)
        self._by_value: dict[tuple[str, int, str], dict[tuple[str, ...], None]] = defaultdict(dict)
        for atom in atoms:
            self.add(atom)

    def add(self, atom: Atom) -> bool:
        """Add `atom`; True when it was new."""
        args = self._by_pred[atom.pred]
        if atom.args in args:
            return False
        args[atom.args] = None
        for i, value in enumerate(atom.args):
            self._by_value[(atom.pred, i, value)][atom.args] = None
        return True

    def discard(self, atom: Atom) -> None:
        args = self._by_pred[atom.pred]
        if atom.args in args:
            del args[atom.args]
            for i, value in enumerate(atom.args):
                del self._by_value[(atom.pred, i, value)][atom.args]

    def __contains__(self, atom: Atom) -> bool:
        return atom.args in self._by_pred.get(atom.pred, ())

    def args_of(self, pred: str) -> Collection[tuple[str, ...]]:
        return self._by_pred.get(pred, {}).keys()

    def args_with(self, pred: str, position: int, value: str) -> Collection[tuple[str, ...]]:
        """Arguments of the `pred` facts holding `value` at `position`, in insertion order."""
        return self._by_value.get((pred, position, value), {}).keys()

    def atoms(self) -> Iterator[Atom]:
        for pred, tuples in self._by_pred.items():
            for args in tuples:
                yield Atom(pred, args)

    def copy(self) -> Facts:
        out = Facts()
        for pred, tuples in self._by_pred.items():
            out._by_pred[pred] = dict(tuples)
        for key, tuples in self._by_value.items():
            out._by_value[key] = dict(tuples)
        return out


def is_variable(term: str) -> bool:
    return term.startswith("?")


class State:
    """Facts plus the domain's derived predicates, evaluated on demand."""

    def __init__(self, domain: Domain, facts: Facts):
        self.domain = domain
        self.facts = facts
        self._axioms = defaultdict(list)
        for axiom in domain.axioms:
            self._axioms[axiom.head.pred].append(axiom)

    def holds(self, literal: Literal) -> bool:
        """Truth of a ground literal."""
        atom = literal.atom
        if atom.pred == EQUALITY:
            value = atom.args[0] == atom.args[1]
        elif atom.pred in self._axioms:
            value = any(True for _ in self.derivations(atom))
        else:
            value = atom in self.facts
        return value == literal.positive

    def derivations(self, atom: Atom) -> Iterator[dict[str, str]]:
        """The bindings of the rules' variables that derive a ground `atom` (none: it is false)."""
        for axiom in self._axioms.get(atom.pred, ()):
            binding = dict(zip(axiom.head.args, atom.args))
            yield from match(axiom.body, self, binding)


def match(literals: Iterable[Literal], state: State | Facts, binding: dict[str, str] | None = None) -> Iterator[dict[str, str]]:
    """Every extension of `binding` that makes all `literals` true. Variables must occur in a positive
    non-derived literal (safe conjunctions); other literals are checked once ground."""
    if isinstance(state, Facts):
        facts, derived = state, frozenset()
    else:
        facts, derived = state.facts, state.domain.derived
    joins = [l for l in literals if l.positive and l.atom.pred != EQUALITY and l.atom.pred not in derived]
    checks = [l for l in literals if l not in joins]
    yield from _join(joins, checks, facts, state, dict(binding or {}))


def _join(joins, checks, facts: Facts, state, binding):
    if not joins:
        for literal in checks:
            ground = Literal(literal.atom.substitute(binding), literal.positive)
            if any(is_variable(a) for a in ground.atom.args):
                raise ValueError(f"unsafe literal {literal}: its variables are not bound by a positive literal")
            if isinstance(state, Facts):
                if ground.atom.pred == EQUALITY:
                    if (ground.atom.args[0] == ground.atom.args[1]) != ground.positive:
                        return
                elif (ground.atom in facts) != ground.positive:
                    return
            elif not state.holds(ground):
                return
        yield binding
        return
    # Join the literal with the fewest candidate facts first.
    literal = min(joins, key=lambda l: len(facts.args_of(l.atom.pred)))
    rest = [l for l in joins if l is not literal]
    fixed, same, free = _pattern(literal.atom.args, binding)
    pred = literal.atom.pred
    candidates = min((facts.args_with(pred, i, v) for i, v in fixed), key=len) if fixed else facts.args_of(pred)
    for args in candidates:
        if all(args[i] == v for i, v in fixed) and all(args[i] == args[j] for i, j in same):
            extended = dict(binding)
            for i, var in free:
                extended[var] = args[i]
            yield from _join(rest, checks, facts, state, extended)


def _pattern(pattern: tuple[str, ...], binding: dict[str, str]):
    """A literal's arguments under `binding` as checks on a fact's arguments: (position, value) pairs
    that must match, (position, earlier position) pairs of a repeated free variable, and the
    (position, variable) pairs that the fact binds."""
    fixed, same, free, first = [], [], [], {}
    for i, term in enumerate(pattern):
        if not is_variable(term):
            fixed.append((i, term))
        elif term in binding:
            fixed.append((i, binding[term]))
        elif term in first:
            same.append((i, first[term]))
        else:
            first[term] = i
            free.append((i, term))
    return fixed, same, free


@dataclass(frozen=True)
class Violation:
    literal: Literal  # the ground condition that is false
    message: str
    # a negated derived condition: the objects of every derivation of its atom (what makes it true)
    because_of: tuple[str, ...] = ()


def simulate(domain: Domain, init: Facts, steps: Iterable[tuple[str, tuple[str, ...]]], goal: Iterable[Literal]) -> Violation | None:
    """Apply ground actions from `init`; None when every precondition and the goal hold, else the
    first false condition."""
    state = State(domain, init.copy())
    for k, (name, args) in enumerate(steps):
        action = domain.action_by_name[name]
        binding = dict(zip(action.params, args))
        for literal in action.precondition:
            ground = Literal(literal.atom.substitute(binding), literal.positive)
            if not state.holds(ground):
                because_of = () if ground.positive else tuple(dict.fromkeys(
                    v for d in state.derivations(ground.atom) for v in d.values() if v not in ground.atom.args))
                return Violation(ground, f"step {k} ({name} {' '.join(args)}): precondition {ground} is false", because_of)
        for atom in action.delete:
            state.facts.discard(atom.substitute(binding))
        for atom in action.add:
            state.facts.add(atom.substitute(binding))
    for literal in goal:
        if not state.holds(literal):
            return Violation(literal, f"goal {literal} is false at the end of the plan")
    return None
