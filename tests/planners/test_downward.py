import time

from planners.downward import find_plan

DOMAIN = """(define (domain line)
 (:requirements :strips :action-costs :derived-predicates :negative-preconditions)
 (:predicates (at ?x) (link ?x ?y) (blocked ?x) (danger ?x))
 (:functions (total-cost))
 (:derived (danger ?x) (blocked ?x))
 (:action go :parameters (?x ?y) :precondition (and (at ?x) (link ?x ?y) (not (danger ?y)))
   :effect (and (at ?y) (not (at ?x)) (increase (total-cost) 1))))
"""


def problem(blocked: str = "") -> str:
    return f"""(define (problem p) (:domain line) (:objects a b c)
 (:init (at a) (link a b) (link b c) {blocked} (= (total-cost) 0))
 (:goal (at c)) (:metric minimize (total-cost)))"""


def test_solves_with_derived_predicates():
    result = find_plan(DOMAIN, problem(), timeout_s=10)
    assert result.solved and result.steps == (("go", ("a", "b")), ("go", ("b", "c"))) and result.cost == 2


def test_reports_unsolvable():
    assert find_plan(DOMAIN, problem("(blocked b)"), timeout_s=10).status == "unsolvable"


def test_time_limit_is_kept_and_errors_are_reported():
    fresh = problem("(link c a)")  # a text no other test plans, so no cached answer
    start = time.perf_counter()
    assert find_plan(DOMAIN, fresh, timeout_s=0.001).status == "timeout"
    assert time.perf_counter() - start < 1.0
    assert find_plan(DOMAIN, "(define (problem", timeout_s=10).status == "error"
    result = find_plan(DOMAIN, fresh, timeout_s=10)  # the translator worker restarts; timeouts are not cached
    assert result.solved and not result.cached


def test_repeated_task_answered_from_cache():
    first = find_plan(DOMAIN, problem("(link a c)"), timeout_s=10)
    again = find_plan(DOMAIN, problem("(link a c)"), timeout_s=0.001)
    assert first.solved and not first.cached and first.steps == (("go", ("a", "c")),)
    assert again.cached and again.steps == first.steps and again.cost == first.cost
    assert find_plan(DOMAIN, problem("(blocked b) (link c a)"), timeout_s=10).status == "unsolvable"
    assert find_plan(DOMAIN, problem("(blocked b) (link c a)"), timeout_s=0.001).cached
