"""PDDL text for Fast Downward: the domain with each action's cost read from a function of its
parameters, and problems that list those costs.

Optimistic stream outputs enter a problem as objects and the facts certified about them as initial
facts; the cost of a ground action `(cost-<action> args)` is the action's own cost plus the costs of
the optimistic stream instances its arguments depend on, so the task planner weighs which streams a
plan would need (PDDLStream's optimistic planning, with stream costs folded into action costs).
"""

from __future__ import annotations

from collections.abc import Iterable

from planners.pddl import Action, Atom, Axiom, Domain, Literal


def cost_function(action: Action) -> str:
    return f"cost-{action.name}"


def render_domain(domain: Domain) -> str:
    predicates = [f"({p} {' '.join(f'?x{i}' for i in range(n))})".replace(" )", ")") for p, n in domain.predicates.items()]
    functions = ["(total-cost)"] + [f"({cost_function(a)} {' '.join(a.params)})".replace(" )", ")") for a in domain.actions]
    requirements = sorted(set(domain.requirements) | {":action-costs"})
    lines = [
        f"(define (domain {domain.name})",
        f"  (:requirements {' '.join(requirements)})",
        "  (:predicates " + "\n    ".join(predicates) + ")",
        "  (:functions " + " ".join(functions) + ")",
    ]
    lines += [_render_action(a) for a in domain.actions]
    lines += [_render_axiom(ax) for ax in domain.axioms]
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


def _conj(literals: Iterable[Literal | Atom]) -> str:
    return "(and " + " ".join(str(l) for l in literals) + ")"


def _render_action(action: Action) -> str:
    effects = [str(a) for a in action.add] + [f"(not {a})" for a in action.delete]
    cost = f"({cost_function(action)} {' '.join(action.params)})".replace(" )", ")")
    effects.append(f"(increase (total-cost) {cost})")
    return (
        f"  (:action {action.name} :parameters ({' '.join(action.params)})\n"
        f"    :precondition {_conj(action.precondition)}\n"
        f"    :effect (and {' '.join(effects)}))"
    )


def _render_axiom(axiom: Axiom) -> str:
    body = _conj(axiom.body)
    if axiom.variables:
        body = f"(exists ({' '.join(axiom.variables)}) {body})"
    return f"  (:derived {axiom.head} {body})"
