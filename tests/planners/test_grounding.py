"""Grounding the TIAGo domain: derived collisions from failed tests only, never from the block itself;
unsupported axiom bodies are refused with a clear error; equality goals; the solver's deadline."""

import os
import subprocess
import sys
import time

import pytest

from mjx_tamp.errors import PlanningError
from planners.deadline import BudgetSpent, until
from planners.grounding import Grounder, check_groundable
from planners.logic import Facts, match
from planners.pddl import Atom, Literal, load_domain, parse_domain
from planners.solver import _static_preconditions

DOMAIN = load_domain()
INVERTED = frozenset({"cfreeposepose", "cfreetrajpose"})


def atom(text: str) -> Atom:
    pred, *args = text.split()
    return Atom(pred, tuple(args))


def ground_tiago(facts: list[str], failed: list[str], goal=(Literal(atom("on a goal")),)):
    facts = Facts(atom(f) for f in facts)
    keys = _static_preconditions(DOMAIN)
    return Grounder(DOMAIN, INVERTED).ground(facts, [atom(f) for f in failed], lambda a: match(keys[a.name], facts),
                                             lambda action, args: action.cost, goal)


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


def test_sas_text_does_not_depend_on_the_hash_seed():
    """The order of variables and rules steers the search; string hashes change with every interpreter."""
    code = ("from tests.planners.test_grounding import ground_tiago; from planners import sas; import hashlib; "
            "poses = [f'pose {o} p{i}' for o in 'abc' for i in range(4)]; "
            "failed = [f'cfreeposepose {o} p{i} {o2} p{j}' for o in 'abc' for o2 in 'abc' if o != o2 "
            "for i in range(4) for j in range(4) if (i + j) % 3 == 0]; "
            "failed += [f'cfreetrajpose t{k} {o} p{i}' for k in range(8) for o, i in (('b', 1), ('c', 2)) if k % 3]; "
            "trajs = [f'atraj t{k}' for k in range(20)]; "
            "task = ground_tiago(poses + trajs + ['atpose a p0', 'atpose b p1', 'atpose c p2', 'supported a p0 goal'], failed); "
            "print(len(task.axioms), hashlib.sha1(sas.render(task).encode()).hexdigest())")
    outputs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                              env=os.environ | {"PYTHONHASHSEED": str(seed)}).stdout for seed in (1, 2, 3)}
    assert len(outputs) == 1 and int(outputs.pop().split()[0]) > 5


@pytest.mark.parametrize("args, positive, reachable", [(("a", "a"), True, True), (("a", "a"), False, False),
                                                       (("a", "b"), True, False), (("a", "b"), False, True)])
def test_equality_in_the_goal_is_decided_on_the_names(args, positive, reachable):
    task = ground_tiago(["atpose a p1"], [], goal=[Literal(Atom("=", args), positive)])
    assert task.reachable == reachable


def test_grounding_stops_once_the_deadline_passed():
    facts = Facts([atom("atpose a p1")])
    grounder = Grounder(DOMAIN, INVERTED)

    def every_param_x(action):  # one binding per action
        return [dict.fromkeys(action.params, "x")]

    with until(time.perf_counter() - 1.0), pytest.raises(BudgetSpent):
        grounder.ground(facts, [], every_param_x, lambda action, args: action.cost, [])
    assert grounder.ground(facts, [], every_param_x, lambda action, args: action.cost, []).reachable


def test_the_passes_after_the_action_bindings_stop_once_the_deadline_passed():
    # no action binding, so only the axioms and the reachability pass can notice the deadline
    facts = Facts(atom(f) for f in ["pose a p1", "pose a p2", "pose b p3", "atpose a p1", "atpose b p3"])
    grounder = Grounder(DOMAIN, INVERTED)
    failed = [atom("cfreeposepose a p2 b p3")]
    with until(time.perf_counter() - 1.0), pytest.raises(BudgetSpent):
        grounder.ground(facts, failed, lambda action: [], lambda action, args: action.cost, [])
    assert grounder.ground(facts, failed, lambda action: [], lambda action, args: action.cost, []).axioms
