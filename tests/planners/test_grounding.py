"""Grounding the TIAGo domain: derived collisions from failed tests only, never from the block itself;
unsupported axiom bodies are refused with a clear error."""

import pytest

from mjx_tamp.errors import PlanningError
from planners.grounding import Grounder, check_groundable
from planners.logic import Facts, match
from planners.pddl import Atom, Literal, load_domain, parse_domain
from planners.solver import _static_preconditions

DOMAIN = load_domain()
INVERTED = frozenset({"cfreeposepose", "cfreetrajpose"})


def atom(text: str) -> Atom:
    pred, *args = text.split()
    return Atom(pred, tuple(args))


def ground_tiago(facts: list[str], failed: list[str]):
    facts = Facts(atom(f) for f in facts)
    keys = _static_preconditions(DOMAIN)
    return Grounder(DOMAIN, INVERTED).ground(facts, [atom(f) for f in failed], lambda a: match(keys[a.name], facts),
                                             lambda action, args: action.cost, [Literal(atom("on a goal"))])


def test_unsafe_pose_comes_from_other_blocks_where_they_are():
    facts = ["pose a p1", "pose a p2", "pose b p3", "atpose a p1", "atpose b p3", "supported a p2 goal"]
    # a's own poses overlap (a failed test of a against itself) and p2 collides with b at p3
    task = ground_tiago(facts, ["cfreeposepose a p2 a p1", "cfreeposepose a p2 b p3"])
    unsafe = {(ax.head, ax.body) for ax in task.axioms if ax.head.pred == "unsafepose"}
    assert unsafe == {(atom("unsafepose a p2"), (atom("atpose b p3"),))}
    assert not task.reachable  # no action moves a to p2: the goal (on a goal) cannot be reached


def test_check_groundable_refuses_nested_derived_predicates():
    nested = parse_domain("""(define (domain d) (:requirements :strips :derived-predicates)
     (:predicates (p ?x) (q ?x) (r ?x))
     (:derived (q ?x) (p ?x))
     (:derived (r ?x) (q ?x))
     (:action a :parameters (?x) :precondition (and (r ?x)) :effect (and (p ?x))))""")
    with pytest.raises(PlanningError, match="derived predicate r uses derived predicate q"):
        check_groundable(nested)
    check_groundable(DOMAIN)
