"""PDDL text for Fast Downward: the domain with each action's cost read from a function of its
parameters, and problems that list those costs.

Optimistic stream outputs enter a problem as objects and the facts certified about them as initial
facts; the cost of a ground action `(cost-<action> args)` is the action's own cost plus the costs of
the optimistic stream instances its arguments depend on, so the task planner weighs which streams a
plan would need (PDDLStream's optimistic planning, with stream costs folded into action costs).

Test predicates that the domain only uses negated (the collision tests) are inverted: `(not (P x))`
is written `(failed-P x)`, and a problem lists only the tests that failed, instead of every test
that passed or is assumed to pass on optimistic values (far fewer facts).
"""

from __future__ import annotations

from collections.abc import Iterable

from planners.pddl import Action, Atom, Axiom, Domain, Literal


def cost_function(action: Action) -> str:
    return f"cost-{action.name}"


def failed_pred(pred: str) -> str:
    return f"failed-{pred}"


def render_domain(domain: Domain, inverted: frozenset[str] = frozenset()) -> str:
    """The domain; `inverted` names the negated-only test predicates to write as `failed-` facts."""
    arities = dict(domain.predicates) | {failed_pred(p): domain.predicates[p] for p in sorted(inverted)}
    predicates = [f"({p} {' '.join(f'?x{i}' for i in range(n))})".replace(" )", ")") for p, n in arities.items()]
    functions = ["(total-cost)"] + [f"({cost_function(a)} {' '.join(a.params)})".replace(" )", ")") for a in domain.actions]
    requirements = sorted(set(domain.requirements) | {":action-costs"})
    lines = [
        f"(define (domain {domain.name})",
        f"  (:requirements {' '.join(requirements)})",
        "  (:predicates " + "\n    ".join(predicates) + ")",
        "  (:functions " + " ".join(functions) + ")",
    ]
    lines += [_render_action(a, inverted) for a in domain.actions]
    lines += [_render_axiom(ax, inverted) for ax in domain.axioms]
    lines.append(")")
    return "\n".join(lines) + "\n"


def render_problem(
    domain: Domain,
    objects: Iterable[str],
    init: Iterable[Atom],
    costs: Iterable[tuple[Atom, int]],
    goal: Iterable[Literal],
) -> str:
    """`costs` pairs each ground cost atom `(cost-<action> args)` with its integer value."""
    init_lines = [str(a) for a in init] + ["(= (total-cost) 0)"]
    init_lines += [f"(= {atom} {cost})" for atom, cost in costs]
    return "\n".join([
        f"(define (problem {domain.name}-problem) (:domain {domain.name})",
        f"  (:objects {' '.join(sorted(set(objects)))})",
        "  (:init " + "\n    ".join(init_lines) + ")",
        f"  (:goal (and {' '.join(str(l) for l in goal)}))",
        "  (:metric minimize (total-cost)))",
    ]) + "\n"


def _literal(literal: Literal, inverted: frozenset[str]) -> str:
    atom = literal.atom
    if atom.pred in inverted:
        if literal.positive:
            raise ValueError(f"{atom.pred} is used positively: it cannot be inverted")
        return str(Atom(failed_pred(atom.pred), atom.args))
    return str(literal)


def _conj(literals: Iterable[Literal], inverted: frozenset[str] = frozenset()) -> str:
    return "(and " + " ".join(_literal(l, inverted) for l in literals) + ")"


def _render_action(action: Action, inverted: frozenset[str]) -> str:
    effects = [str(a) for a in action.add] + [f"(not {a})" for a in action.delete]
    cost = f"({cost_function(action)} {' '.join(action.params)})".replace(" )", ")")
    effects.append(f"(increase (total-cost) {cost})")
    return (
        f"  (:action {action.name} :parameters ({' '.join(action.params)})\n"
        f"    :precondition {_conj(action.precondition, inverted)}\n"
        f"    :effect (and {' '.join(effects)}))"
    )


def _render_axiom(axiom: Axiom, inverted: frozenset[str]) -> str:
    body = _conj(axiom.body, inverted)
    if axiom.variables:
        body = f"(exists ({' '.join(axiom.variables)}) {body})"
    return f"  (:derived {axiom.head} {body})"
