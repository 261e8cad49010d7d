"""Fast Downward's search on tasks the solver grounds itself: plans, unsolvable tasks, time limits,
errors and the cache; and, against a brute-force search over planners.logic's semantics, optimal
costs on random tasks with derived predicates, negated conditions and inverted tests."""

import heapq
import itertools
import time

import numpy as np
import pytest

from planners import sas
from planners.deadline import BudgetSpent, until
from planners.downward import find_plan
from planners.grounding import Grounder, GroundTask
from planners.logic import Facts, State, match
from planners.pddl import Atom, Literal, parse_domain

# A line of places: go needs a link and no danger at the target; an armed mine makes the places near it
# dangerous unless it is out of reach there, a test the domain uses only negated (`reach` inverted:
# listed by its failures); disarming costs 3.
DOMAIN = parse_domain("""(define (domain mines)
 (:requirements :strips :negative-preconditions :derived-predicates :equality :action-costs)
 (:predicates (at ?x) (link ?x ?y) (armed ?m) (near ?m ?x) (reach ?m ?x) (visited ?x) (danger ?x))
 (:derived (danger ?y) (exists (?m) (and (armed ?m) (near ?m ?y) (not (reach ?m ?y)))))
 (:action go :parameters (?x ?y)
   :precondition (and (at ?x) (link ?x ?y) (not (danger ?y)) (not (= ?x ?y)))
   :effect (and (at ?y) (visited ?y) (not (at ?x)) (increase (total-cost) 1)))
 (:action disarm :parameters (?m ?x)
   :precondition (and (at ?x) (near ?m ?x) (armed ?m))
   :effect (and (not (armed ?m)) (increase (total-cost) 3))))""")
INVERTED = frozenset({"reach"})
SEARCH_OPTIMAL = ("--search", "astar(blind())")


def atom(text: str) -> Atom:
    pred, *args = text.split()
    return Atom(pred, tuple(args))


def task(facts: list[str], failed: list[str] = (), goal: str = "at c", costs: dict | None = None):
    """`costs`: ground action arguments -> cost, in place of the action's own (as the solver prices them)."""
    facts = Facts(atom(f) for f in facts)
    static = {"go": [Literal(atom("link ?x ?y"))], "disarm": [Literal(atom("near ?m ?x"))]}
    return Grounder(DOMAIN, INVERTED).ground(facts, [atom(f) for f in failed], lambda a: match(static[a.name], facts),
                                             lambda action, args: (costs or {}).get(args, action.cost), [Literal(atom(goal))])


LINE = ["at a", "link a b", "link b c"]


def test_solves_with_derived_predicates():
    result = find_plan(task(LINE), timeout_s=10)
    assert result.solved and result.steps == (("go", ("a", "b")), ("go", ("b", "c"))) and result.cost == 2


def test_inverted_tests_count_only_where_they_failed():
    mined = LINE + ["armed m", "near m b"]
    assert find_plan(task(mined), timeout_s=10).solved  # no failed test: out of reach of b
    result = find_plan(task(mined + ["near m a"], failed=["reach m b"]), timeout_s=10)
    assert result.solved and result.steps[0] == ("disarm", ("m", "a")) and result.cost == 5


def test_the_default_search_returns_a_cheaper_plan_than_its_first():
    # going to c directly costs 2, through b 2 + 1: the lazy search alone answers through b
    triangle = task(["at a", "link a b", "link b c", "link a c"], costs={("a", "b"): 2, ("b", "c"): 1, ("a", "c"): 2})
    lazy_only = ("--evaluator", "h=ff()", "--search", "lazy_wastar([h], preferred=[h], w=3)")
    assert find_plan(triangle, timeout_s=10, search=lazy_only).cost == 3
    result = find_plan(triangle, timeout_s=10)
    assert result.solved and result.steps == (("go", ("a", "c")),) and result.cost == 2
    # a search killed while it looks for a cheaper plan answers with the cheapest it has found
    forever = ("--evaluator", "h=ff()", "--search", "iterated([lazy_wastar([h], preferred=[h], w=3), "
               "eager_wastar([h], w=1)], repeat_last=true, continue_on_solve=true, pass_bound=false)")
    killed = find_plan(triangle, timeout_s=1.0, search=forever)
    assert killed.solved and killed.cost == 2


def test_unsolvable_and_unreachable_tasks():
    blocked = find_plan(task(LINE + ["armed m", "near m b"], failed=["reach m b"]), timeout_s=10)
    assert blocked.status == "unsolvable"  # only the search can tell: relaxed, danger is no obstacle
    no_link = task(["at a", "link a b"])
    assert not no_link.reachable
    assert find_plan(no_link, timeout_s=10).status == "unsolvable"


def test_reachability_prunes_actions_and_conditions():
    ground_task = task(LINE + ["link c d", "link e f"])
    assert {a.args for a in ground_task.actions} == {("a", "b"), ("b", "c"), ("c", "d")}  # not (e f)
    assert atom("at e") not in ground_task.fluents and not ground_task.derived  # no danger can be derived
    # go a b: no prevail condition (the negated danger is dropped), (at a) true -> false, two atoms made true
    assert "begin_operator\ngo a b\n0\n3\n0 0 0 1\n" in sas.render(ground_task)


def test_writing_the_task_stops_once_the_solver_deadline_passed():
    ground_task = task(LINE)
    with until(time.perf_counter() - 1.0), pytest.raises(BudgetSpent):
        find_plan(ground_task, timeout_s=10)  # its own limit is not spent: the solver's deadline is
    assert find_plan(ground_task, timeout_s=10).solved


def grid_task(n: int) -> GroundTask:
    """An n x n grid of places linked both ways, the goal z one step from the corner but mined: unsolvable,
    yet only an exhaustive search can tell, and blind search over the visited places takes long (n = 5: over
    20 s on a 2-core CPU)."""
    steps = ((0, 1), (1, 0), (0, -1), (-1, 0))
    links = [f"link p{i}{j} p{i + di}{j + dj}" for i in range(n) for j in range(n) for di, dj in steps
             if 0 <= i + di < n and 0 <= j + dj < n]
    return task(["at p00", "link p00 z", "armed m", "near m z", *links], failed=["reach m z"], goal="at z")


def test_time_limit_is_kept_and_errors_are_reported():
    long_search = grid_task(5)
    for _ in range(2):  # timeouts are not cached: the second call searches again
        start = time.perf_counter()
        result = find_plan(long_search, timeout_s=0.3, search=SEARCH_OPTIMAL)
        assert result.status == "timeout" and "killed" in result.message and not result.cached
        assert time.perf_counter() - start < 1.3  # killed at the limit, not left to finish
    assert find_plan(grid_task(4), timeout_s=10, search=SEARCH_OPTIMAL).status == "unsolvable"  # a search that ends
    fresh = task(LINE + ["link c a"])  # a task no other test plans, so no cached answer
    error = find_plan(fresh, timeout_s=10, search=("--search", "no_such_search()"))
    assert error.status == "error" and "exit code" in error.message
    result = find_plan(fresh, timeout_s=10)  # errors are not cached
    assert result.solved and not result.cached


def test_repeated_task_answered_from_cache():
    first = find_plan(task(LINE + ["link a c"]), timeout_s=10)
    again = find_plan(task(LINE + ["link a c"]), timeout_s=0.001)
    assert first.solved and not first.cached and first.steps == (("go", ("a", "c")),)
    assert again.cached and again.steps == first.steps and again.cost == first.cost
    renamed = find_plan(task(LINE + ["link a c"]), timeout_s=10, rename={"c": "z"})
    assert not renamed.cached and renamed.steps == (("go", ("a", "z")),)


def optimal_cost(facts: list[str], failed: list[str], goal: str) -> int | None:
    """Uniform-cost search over planners.logic's semantics, every action on every object tuple."""
    init = Facts(atom(f) for f in facts)
    objects = sorted({a for f in facts for a in atom(f).args})
    fluent = {"at", "armed", "visited"}
    static = [a for a in init.atoms() if a.pred not in fluent]
    passed = [atom(f"reach {m} {x}") for m in objects for x in objects if f"reach {m} {x}" not in failed]
    start = frozenset(a for a in init.atoms() if a.pred in fluent)
    frontier, seen, tie = [(0, 0, start)], set(), itertools.count(1)
    while frontier:
        cost, _, state = heapq.heappop(frontier)
        if state in seen:
            continue
        seen.add(state)
        holds = State(DOMAIN, Facts([*static, *passed, *state])).holds
        if holds(Literal(atom(goal))):
            return cost
        for action in DOMAIN.actions:
            for args in itertools.product(objects, repeat=len(action.params)):
                binding = dict(zip(action.params, args))
                if all(holds(Literal(l.atom.substitute(binding), l.positive)) for l in action.precondition):
                    after = (state - {a.substitute(binding) for a in action.delete}) | {a.substitute(binding) for a in action.add}
                    heapq.heappush(frontier, (cost + action.cost, next(tie), frozenset(after)))
    return None


@pytest.mark.parametrize("seed", range(12))
def test_optimal_costs_match_a_brute_force_search(seed):
    """Random tasks; these seeds give plans of 2-6 cost with and without disarming, and unsolvable ones."""
    rng = np.random.default_rng(seed)
    places = ["a", "b", "c", "d", "e", "f"]
    facts = ["at a"] + [f"link {x} {y}" for x in places for y in places
                        if x != y and {x, y} != {"a", "f"} and rng.random() < 0.3]
    mines = ["m", "n"]
    facts += [f"armed {m}" for m in mines] + [f"near {m} {x}" for m in mines for x in places if rng.random() < 0.35]
    failed = [f"reach {m} {x}" for m in mines for x in places if rng.random() < 0.5]
    expected = optimal_cost(facts, failed, "visited f")
    result = find_plan(task(facts, failed, "visited f"), timeout_s=20, search=SEARCH_OPTIMAL)
    assert result.status == ("unsolvable" if expected is None else "solved")
    assert result.cost == expected
