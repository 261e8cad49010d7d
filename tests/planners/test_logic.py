from planners.logic import Facts, State, match, simulate
from planners.pddl import Atom, Literal, load_domain


def atom(text: str) -> Atom:
    pred, *args = text.split()
    return Atom(pred, tuple(args))


def test_match_joins_and_checks_negations():
    facts = Facts([atom("pose a p1"), atom("pose b p2"), atom("atpose b p2"), atom("cfreeposepose a p1 b p2")])
    body = [Literal(atom("pose ?o2 ?p2")), Literal(atom("atpose ?o2 ?p2")),
            Literal(atom("cfreeposepose a p1 ?o2 ?p2"), positive=False)]
    assert list(match(body, facts)) == []
    facts.discard(atom("cfreeposepose a p1 b p2"))
    assert list(match(body, facts)) == [{"?o2": "b", "?p2": "p2"}]


def test_match_on_facts_decides_equality():
    facts = Facts([atom("pose a p1"), atom("pose b p2")])
    body = [Literal(atom("pose ?o ?p")), Literal(atom("pose ?o2 ?p2")), Literal(atom("= ?o ?o2"), positive=False)]
    assert [(b["?o"], b["?o2"]) for b in match(body, facts)] == [("a", "b"), ("b", "a")]
    same = [Literal(atom("pose ?o ?p")), Literal(atom("pose ?o2 ?p2")), Literal(atom("= ?o ?o2"))]
    assert [(b["?o"], b["?o2"]) for b in match(same, facts)] == [("a", "a"), ("b", "b")]


def test_derived_unsafe_pose_follows_collision_facts():
    domain = load_domain()
    facts = Facts([atom("pose a p1"), atom("pose b p2"), atom("atpose b p2")])
    state = State(domain, facts)
    unsafe = Literal(atom("unsafepose a p1"))
    assert state.holds(unsafe)
    facts.add(atom("cfreeposepose a p1 b p2"))
    assert not state.holds(unsafe)


def test_simulate_reports_the_first_false_precondition():
    domain = load_domain()
    init = Facts([atom("bconf q0"), atom("bconf q1"), atom("atbconf q0"), atom("canmove"), atom("basemotion q0 t q1")])
    assert simulate(domain, init, [("move_base", ("q0", "q1", "t"))], [Literal(atom("atbconf q1"))]) is None
    violation = simulate(domain, init, [("move_base", ("q0", "q1", "t"))] * 2, [])
    assert violation.message.startswith("step 1") and violation.literal == Literal(atom("atbconf q0"))


def test_a_false_negated_derived_precondition_names_what_derives_it():
    domain = load_domain()
    init = Facts([atom(f) for f in ["kin a p1 g q t", "atgrasp a g", "atbconf q", "atraj t", "pose a p1",
                                    "pose b p2", "atpose b p2", "pose c p3", "atpose c p3", "cfreeposepose a p1 c p3",
                                    "cfreetrajpose t b p2", "cfreetrajpose t c p3"]])
    violation = simulate(domain, init, [("place", ("a", "p1", "g", "q", "t"))], [])
    assert violation.literal == Literal(atom("unsafepose a p1"), positive=False)
    assert violation.because_of == ("b", "p2")  # c at p3 is collision-free


def test_facts_iterate_in_insertion_order_whatever_the_hash_seed():
    """Matching order steers the solver's search; string hashes change with every interpreter."""
    names = [f"p{i}" for i in range(50)]
    facts = Facts([atom(f"pose a {n}") for n in names])
    facts.discard(atom("pose a p7"))
    expected = [{"?p": n} for n in names if n != "p7"]
    assert list(match([Literal(atom("pose a ?p"))], facts)) == expected
    assert [a.args[1] for a in facts.copy().atoms()] == [n for n in names if n != "p7"]
