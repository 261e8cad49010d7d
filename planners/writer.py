"""PDDL text for Fast Downward: the domain plus one action schema per non-test stream, and problems.

A stream action `stream-<name>` turns an optimistic stream instance, listed as the fact
`(inst-<name> inputs... outputs...)`, into its certified facts at a cost `(cost-<name> ...)`; so the
task planner chooses which streams to evaluate while it plans (PDDLStream's optimistic planning).
"""

from __future__ import annotations

from collections.abc import Iterable

from planners.pddl import Action, Atom, Axiom, Domain, Literal, StreamDecl

STREAM_ACTION_PREFIX = "stream-"


def instance_pred(decl: StreamDecl) -> str:
    return f"inst-{decl.name}"


def cost_function(decl: StreamDecl) -> str:
    return f"cost-{decl.name}"


def stream_action_name(decl: StreamDecl) -> str:
    return STREAM_ACTION_PREFIX + decl.name


def render_domain(domain: Domain, streams: Iterable[StreamDecl]) -> str:
    streams = [s for s in streams if not s.is_test]
    predicates = [f"({p} {' '.join(f'?x{i}' for i in range(n))})".replace(" )", ")") for p, n in domain.predicates.items()]
    functions = ["(total-cost)"]
    for decl in streams:
        params = " ".join(decl.inputs + decl.outputs)
        predicates.append(f"({instance_pred(decl)} {params})")
        functions.append(f"({cost_function(decl)} {params})")
    requirements = sorted(set(domain.requirements) | {":action-costs"})
    constants = stream_constants(streams)
    lines = [
        f"(define (domain {domain.name})",
        f"  (:requirements {' '.join(requirements)})",
        *([f"  (:constants {' '.join(constants)})"] if constants else []),
        "  (:predicates " + "\n    ".join(predicates) + ")",
        "  (:functions " + " ".join(functions) + ")",
    ]
    lines += [_render_action(a) for a in domain.actions]
    lines += [_render_stream_action(s) for s in streams]
    lines += [_render_axiom(ax) for ax in domain.axioms]
    lines.append(")")
    return "\n".join(lines) + "\n"


def stream_constants(streams: Iterable[StreamDecl]) -> list[str]:
    """Objects that stream declarations name (not variables): domain constants in the PDDL."""
    names = {a for s in streams for atom in s.domain + s.certified for a in atom.args if not a.startswith("?")}
    return sorted(names)


def render_problem(
    domain: Domain,
    objects: Iterable[str],
    init: Iterable[Atom],
    costs: Iterable[tuple[Atom, int]],
    goal: Iterable[Literal],
) -> str:
    """`costs` pairs each stream instance atom `(cost-<name> args)` with its integer cost;
    `objects` must leave out the domain's constants."""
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
    effects.append(f"(increase (total-cost) {action.cost})")
    return (
        f"  (:action {action.name} :parameters ({' '.join(action.params)})\n"
        f"    :precondition {_conj(action.precondition)}\n"
        f"    :effect (and {' '.join(effects)}))"
    )


def _render_stream_action(decl: StreamDecl) -> str:
    params = decl.inputs + decl.outputs
    instance = Atom(instance_pred(decl), params)
    cost = f"(increase (total-cost) ({cost_function(decl)} {' '.join(params)}))"
    return (
        f"  (:action {stream_action_name(decl)} :parameters ({' '.join(params)})\n"
        f"    :precondition {_conj((instance, *decl.domain))}\n"
        f"    :effect (and {' '.join(str(a) for a in decl.certified)} {cost}))"
    )


def _render_axiom(axiom: Axiom) -> str:
    body = _conj(axiom.body)
    if axiom.variables:
        body = f"(exists ({' '.join(axiom.variables)}) {body})"
    return f"  (:derived {axiom.head} {body})"
