import pytest

from mjx_tamp.errors import PlanningError
from planners.pddl import check_streams, load_domain, load_streams, parse_domain, parse_streams
from planners.tiago.streams import STREAM_METHODS, TiagoStreams


def test_domain_has_the_papers_skills_and_derived_predicates():
    domain = load_domain()
    assert {a.name for a in domain.actions} == {"move_base", "pick", "place", "align", "push"}
    assert domain.derived == {"on", "unsafepose", "unsafeatraj"}
    assert {"graspable", "alignable"} <= set(domain.predicates)


def test_every_stream_has_a_function_and_certifies_declared_predicates():
    domain, streams = load_domain(), load_streams()
    check_streams(domain, streams)
    for decl in streams:
        method = decl.name.replace("-", "_")
        assert method in STREAM_METHODS and callable(getattr(TiagoStreams, method)), decl.name
        for atom in decl.certified:
            assert atom.pred in domain.predicates and atom.pred not in domain.derived
    assert len(STREAM_METHODS) == len(streams)


def test_tests_are_streams_without_outputs():
    tests = {s.name for s in load_streams() if s.is_test}
    assert tests == {"test-reach-at-base", "test-cfree-pose-pose", "test-cfree-traj-pose"}


@pytest.mark.parametrize("text, message", [
    ("(define (domain d) (:predicates (p ?x))", "unclosed"),
    ("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (q ?x) :effect (p ?x)))", "not declared"),
    ("(define (domain d) (:predicates (p ?x)) (:action a :parameters () :precondition (p ?y) :effect (p ?y)))", "not parameters"),
    ("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x ?x) :effect (p ?x)))", "arguments"),
])
def test_malformed_domains_raise_planning_errors(text, message):
    with pytest.raises(PlanningError, match=message):
        parse_domain(text)


def test_stream_certifying_an_unknown_predicate_is_rejected():
    streams = parse_streams("(define (stream s) (:stream f :inputs (?o) :domain (graspable ?o) :outputs (?g) :certified (magic ?o ?g)))")
    with pytest.raises(PlanningError, match="magic"):
        check_streams(load_domain(), streams)


def test_stream_outputs_must_be_declared():
    with pytest.raises(PlanningError, match="undeclared"):
        parse_streams("(define (stream s) (:stream f :inputs (?o) :domain (graspable ?o) :outputs () :certified (grasp ?o ?g)))")
