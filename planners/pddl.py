"""The PDDL subset of the TAMP domain and stream files, parsed into small frozen records.

Domain: untyped predicates, actions whose preconditions are conjunctions of (possibly negated)
literals and whose effects add and delete atoms with a constant cost, and derived predicates defined
by `(exists (vars) (and literals))`. Streams (PDDLStream's declarations): inputs, domain atoms,
outputs, certified atoms; a stream without outputs is a test.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from mjx_tamp.errors import PlanningError
from planners.sexpr import SExpr, keyword_sections, parse

PDDL_DIR = Path(__file__).with_name("pddl")
EQUALITY = "="


@dataclass(frozen=True)
class Atom:
    pred: str
    args: tuple[str, ...]

    def substitute(self, binding: dict[str, str]) -> Atom:
        return Atom(self.pred, tuple(binding.get(a, a) for a in self.args))

    def __str__(self) -> str:
        return f"({' '.join((self.pred, *self.args))})"


@dataclass(frozen=True)
class Literal:
    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[str, ...]
    precondition: tuple[Literal, ...]
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]
    cost: int


@dataclass(frozen=True)
class Axiom:
    """`head` holds when some binding of `variables` makes every literal of `body` true."""

    head: Atom
    variables: tuple[str, ...]
    body: tuple[Literal, ...]


@dataclass(frozen=True)
class Domain:
    name: str
    requirements: tuple[str, ...]
    predicates: dict[str, int]  # name -> arity
    actions: tuple[Action, ...]
    axioms: tuple[Axiom, ...]

    @cached_property
    def action_by_name(self) -> dict[str, Action]:
        return {a.name: a for a in self.actions}

    @cached_property
    def derived(self) -> frozenset[str]:
        return frozenset(ax.head.pred for ax in self.axioms)


@dataclass(frozen=True)
class StreamDecl:
    name: str
    inputs: tuple[str, ...]
    domain: tuple[Atom, ...]
    outputs: tuple[str, ...]
    certified: tuple[Atom, ...]

    @property
    def is_test(self) -> bool:
        return not self.outputs


def load_domain(path: Path = PDDL_DIR / "domain.pddl") -> Domain:
    return parse_domain(Path(path).read_text())


def load_streams(path: Path = PDDL_DIR / "stream.pddl") -> tuple[StreamDecl, ...]:
    return parse_streams(Path(path).read_text())


def parse_domain(text: str) -> Domain:
    tree = _expect_define(parse(text), "domain")
    name = tree[1][1]
    requirements, predicates, actions, axioms = (), {}, [], []
    for section in tree[2:]:
        head = section[0]
        if head == ":requirements":
            requirements = tuple(section[1:])
        elif head == ":predicates":
            for decl in section[1:]:
                predicates[decl[0]] = len(decl) - 1
        elif head == ":functions":
            continue  # only (total-cost) is used; costs are constants
        elif head == ":action":
            actions.append(_parse_action(section))
        elif head == ":derived":
            axioms.append(_parse_axiom(section))
        else:
            raise PlanningError(f"domain section {head!r} is not supported (use predicates, actions, derived)")
    domain = Domain(name, requirements, predicates, tuple(actions), tuple(axioms))
    _check_domain(domain)
    return domain


def parse_streams(text: str) -> tuple[StreamDecl, ...]:
    tree = _expect_define(parse(text), "stream")
    decls = []
    for section in tree[2:]:
        if section[0] != ":stream":
            raise PlanningError(f"stream file section {section[0]!r} is not supported (only :stream)")
        keys = keyword_sections(section[2:])
        outputs = tuple(keys.get(":outputs", ()))
        decl = StreamDecl(
            name=section[1],
            inputs=tuple(keys.get(":inputs", ())),
            domain=tuple(lit.atom for lit in _conjunction(keys.get(":domain", ["and"]))),
            outputs=outputs,
            certified=tuple(lit.atom for lit in _conjunction(keys[":certified"])),
        )
        _check_stream_variables(decl)
        decls.append(decl)
    return tuple(decls)


def check_streams(domain: Domain, streams: tuple[StreamDecl, ...]) -> None:
    """Raise PlanningError when a stream uses a predicate the domain does not declare (or derives)."""
    for decl in streams:
        for atom in decl.domain + decl.certified:
            arity = domain.predicates.get(atom.pred)
            if arity is None:
                raise PlanningError(f"stream {decl.name} uses predicate {atom.pred!r}, which the domain does not declare")
            if arity != len(atom.args):
                raise PlanningError(f"stream {decl.name}: {atom} has {len(atom.args)} arguments, the domain says {arity}")
            if atom.pred in domain.derived and atom in decl.certified:
                raise PlanningError(f"stream {decl.name} certifies the derived predicate {atom.pred!r}")


def _expect_define(tree: SExpr, kind: str) -> list:
    if not (isinstance(tree, list) and tree[0] == "define" and tree[1][0] == kind):
        raise PlanningError(f"expected (define ({kind} NAME) ...), got {str(tree)[:80]}")
    return tree


def _parse_literal(expr: SExpr) -> Literal:
    if not isinstance(expr, list) or not expr or not isinstance(expr[0], str):
        raise PlanningError(f"expected a literal, got {expr!r}")
    if expr[0] == "not":
        inner = _parse_literal(expr[1])
        return Literal(inner.atom, not inner.positive)
    if any(isinstance(a, list) for a in expr[1:]):
        raise PlanningError(f"only atoms and (not atom) are supported in conditions, got {expr}")
    return Literal(Atom(expr[0], tuple(expr[1:])))


def _conjunction(expr: SExpr) -> tuple[Literal, ...]:
    if isinstance(expr, list) and expr and expr[0] == "and":
        return tuple(_parse_literal(e) for e in expr[1:])
    return (_parse_literal(expr),)


def _parse_action(section: list) -> Action:
    keys = keyword_sections(section[2:])
    add, delete, cost = [], [], 0
    effects = keys[":effect"]
    for effect in effects[1:] if effects[0] == "and" else [effects]:
        if effect[0] == "increase":
            if effect[1] != ["total-cost"]:
                raise PlanningError(f"action {section[1]}: only (increase (total-cost) N) is supported")
            cost += int(effect[2])
            continue
        literal = _parse_literal(effect)
        (add if literal.positive else delete).append(literal.atom)
    return Action(
        name=section[1],
        params=tuple(keys.get(":parameters", ())),
        precondition=_conjunction(keys.get(":precondition", ["and"])),
        add=tuple(add),
        delete=tuple(delete),
        cost=cost,
    )


def _parse_axiom(section: list) -> Axiom:
    head = _parse_literal(section[1]).atom
    body = section[2]
    variables: tuple[str, ...] = ()
    if body[0] == "exists":
        variables, body = tuple(body[1]), body[2]
    return Axiom(head, variables, _conjunction(body))


def _check_domain(domain: Domain) -> None:
    def check(literal: Literal, scope: set[str], where: str) -> None:
        atom = literal.atom
        if atom.pred == EQUALITY:
            arity = 2
        elif atom.pred in domain.predicates:
            arity = domain.predicates[atom.pred]
        else:
            raise PlanningError(f"{where}: predicate {atom.pred!r} is not declared in :predicates")
        if len(atom.args) != arity:
            raise PlanningError(f"{where}: {atom} has {len(atom.args)} arguments, declared {arity}")
        unbound = [a for a in atom.args if a.startswith("?") and a not in scope]
        if unbound:
            raise PlanningError(f"{where}: variables {unbound} of {atom} are not parameters")

    for action in domain.actions:
        scope = set(action.params)
        for literal in action.precondition:
            check(literal, scope, f"action {action.name}")
        for atom in action.add + action.delete:
            check(Literal(atom), scope, f"action {action.name}")
    for axiom in domain.axioms:
        scope = set(axiom.head.args) | set(axiom.variables)
        check(Literal(axiom.head), scope, f"derived {axiom.head.pred}")
        for literal in axiom.body:
            check(literal, scope, f"derived {axiom.head.pred}")
            if not literal.positive and literal.atom.pred in domain.derived:
                raise PlanningError(f"derived {axiom.head.pred}: negated derived literals are not supported")


def _check_stream_variables(decl: StreamDecl) -> None:
    inputs, outputs = set(decl.inputs), set(decl.outputs)
    if inputs & outputs:
        raise PlanningError(f"stream {decl.name}: {sorted(inputs & outputs)} are both inputs and outputs")
    for atom in decl.domain:
        if not _variables(atom) <= inputs:
            raise PlanningError(f"stream {decl.name}: domain atom {atom} uses variables that are not inputs")
    for atom in decl.certified:
        if not _variables(atom) <= inputs | outputs:
            raise PlanningError(f"stream {decl.name}: certified atom {atom} uses undeclared variables")


def _variables(atom: Atom) -> set[str]:
    return {a for a in atom.args if a.startswith("?")}
