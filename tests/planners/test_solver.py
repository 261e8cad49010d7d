import itertools
import time
from collections import Counter

import pytest

from mjx_tamp.errors import PlanningError
from planners.pddl import Atom, Literal
from planners.problem import Problem
from planners.plan import SolveStats
from planners.solver import DEFAULT_DORMANT_AFTER, DEFAULT_MAX_DEPTH, _Search, solve
from tests.planners.conftest import fake_problem


def _search(problem: Problem) -> _Search:
    """The solver's state before its first round (20 s budget), to look inside one round."""
    return _Search(problem, time.perf_counter() + 20, DEFAULT_MAX_DEPTH, DEFAULT_DORMANT_AFTER, SolveStats())


def test_one_pushed_block_is_move_align_push():
    plan = solve(fake_problem(1), budget_s=20)
    assert plan.solved and plan.skills == ["move_base", "align", "push"]
    push = plan.steps[-1]
    assert push.args["t2"] == "push-traj" and push.args["p2"].startswith("goal-obj_0-region")


def test_three_blocks_shortest_plan_has_nine_skills():
    plan = solve(fake_problem(3), budget_s=30)
    assert plan.solved
    counts = Counter(plan.skills)
    assert counts["align"] == counts["push"] == 1 and counts["pick"] == counts["place"] == 2
    assert len(plan.skills) <= 9


def test_failed_streams_are_recorded_and_retried():
    calls = []

    def flaky_ik(o, p1, p2, a):
        while True:
            calls.append(1)
            yield None if len(calls) < 3 else ("q-ok", "align-traj")

    plan = solve(fake_problem(1, **{"inverse-reachable-kinematics": flaky_ik}), budget_s=20)
    assert plan.solved and plan.stats.stream_failures["inverse-reachable-kinematics"] == 2
    assert plan.stats.task_plans >= 3


def test_collision_tests_reject_bindings():
    # a trajectory that collides with the other block's initial pose forces another plan
    def traj_test(t, o2, p2):
        return not (t == "align-traj" and p2 == "pinit1")

    plan = solve(fake_problem(2, **{"test-cfree-traj-pose": traj_test}), budget_s=20)
    assert plan.solved
    skills = plan.skills
    assert skills.index("place") < skills.index("align")  # the graspable block moves out of the way first


def test_a_pose_that_blocks_later_steps_is_blamed_too():
    # the graspable block's first region pose takes every push goal's place: only another pose for
    # it lets the push through, and the rejected push names that pose only through its derivation
    poses = iter(["blocking", *(f"pose-{k}" for k in range(1000))])

    def sample_pose(o, r):
        while True:
            yield (next(poses) if (o, r) == ("obj_1", "region") else f"pose-{o}-{r}",)

    def pose_test(o, p, o2, p2):  # push goals are named goal-...
        return not ("blocking" in (p, p2) and (p.startswith("goal") or p2.startswith("goal")))

    plan = solve(fake_problem(2, **{"sample-pose": sample_pose, "test-cfree-pose-pose": pose_test}), budget_s=10)
    assert plan.solved, plan.reason
    placed = [s.args["p"] for s in plan.steps if s.name == "place"]
    assert placed[-1] != "blocking"


def test_a_base_that_reaches_no_placement_is_left():
    # the arm reaches no region pose from the base it picked the block from, and each pose it
    # missed is taken by then (a crowded region): only placing from another base succeeds
    names = itertools.count()
    pick_bases, missed = set(), set()

    def ik(o, p, g):
        while True:
            q = f"base-{next(names)}"
            if p == "pinit1":
                pick_bases.add(q)
            yield q, "grasp-traj"

    def ik_at_base(o, p, g, q):
        while True:
            reached = q not in pick_bases or p == "pinit1"
            if not reached:
                missed.add(p)
            yield ("grasp-traj",) if reached else None

    def pose_test(o, p, o2, p2):
        return not {p, p2} & missed

    plan = solve(fake_problem(2, **{"inverse-kinematics": ik, "inverse-kinematics-at-base": ik_at_base,
                                    "test-cfree-pose-pose": pose_test}), budget_s=10)
    assert plan.solved, plan.reason
    assert len(missed) <= 6
    last_place = [s for s in plan.steps if s.name == "place"][-1]
    assert last_place.args["p"] != "pinit1" and last_place.args["q"] not in pick_bases


def test_push_goals_no_alignment_reaches_are_given_up_for_others():
    # the first three goals are out of reach whatever the alignment: new alignments for them
    # must soon cost more than a new goal
    goals = iter([*(f"unreachable-{k}" for k in range(3)), *(f"goal-{k}" for k in range(1000))])

    def push_goal(o, p, r):
        while True:
            yield (next(goals),)

    def reach(o, p1, p2, a):
        while True:
            yield None if p2.startswith("unreachable") else (f"q-{p2}", "align-traj")

    plan = solve(fake_problem(1, **{"sample-push-goal": push_goal, "inverse-reachable-kinematics": reach}), budget_s=10)
    assert plan.solved, plan.reason
    assert plan.stats.stream_failures["inverse-reachable-kinematics"] <= 15


def test_an_action_pays_for_the_instances_that_made_its_arguments_only():
    # the first plan: move to an optimistic base, align, push, on instances not yet called (cost 1
    # each); the base motion's trajectory is built on the base, which is built on the push goal,
    # but the motion pays only for the trajectory's instance and the base's
    problem = fake_problem(1)
    search = _search(problem)
    search.evaluate_tests()
    task = search.instantiate()
    result = search.task_plan(task)
    assert result.solved and [name for name, _ in result.steps] == ["move_base", "align", "push"]
    made_by = [{task.producer[a] for a in args if a in task.producer} for _, args in result.steps]
    assert all(task.instances[i].cost == 1 for used in made_by for i in used)
    actions = sum(problem.domain.action_by_name[name].cost for name, _ in result.steps)
    assert result.cost == actions + sum(len(used) for used in made_by)


def test_a_test_in_a_streams_domain_gates_it_on_concrete_inputs_and_passes_on_optimistic_ones():
    # the reach test refuses base qb for the block's start pose: no fixed-base IK is offered there,
    # while from qa, and from qb for a region pose not yet sampled, it is
    problem = fake_problem(2, **{"test-reach-at-base": lambda o, p, g, q: q != "qb"})
    search = _search(problem)
    for atom in [("grasp", ("obj_1", "g1")), ("graspbase", ("obj_1", "g1", "qa")), ("graspbase", ("obj_1", "g1", "qb"))]:
        search.facts.add(Atom(*atom))
    search.values.update(g1="g1", qa="qa", qb="qb")
    search.evaluate_tests()
    task = search.instantiate()
    at_base = {i.inputs for i in task.instances if i.decl.name == "inverse-kinematics-at-base"}
    assert ("obj_1", "pinit1", "g1", "qa") in at_base and ("obj_1", "pinit1", "g1", "qb") not in at_base
    assert any(p in task.producer and q == "qb" for _, p, _, q in at_base)


def test_unsolvable_problem_ends_within_budget():
    def never(o, p, r):
        while True:
            yield None

    start = time.perf_counter()
    plan = solve(fake_problem(1, **{"sample-push-goal": never}), budget_s=2.0)
    elapsed = time.perf_counter() - start
    assert not plan.solved and plan.reason.startswith("not solved within budget")
    assert elapsed < 3.0 and plan.solve_time_s < 3.0


def test_a_sampler_that_never_succeeds_is_given_up_after_n_calls():
    def never(o, p, r):
        while True:
            yield None

    plan = solve(fake_problem(1, **{"sample-push-goal": never}), budget_s=20.0, give_up_after=5)
    assert not plan.solved and "no task plan" in plan.reason and plan.solve_time_s < 5
    assert plan.stats.stream_calls["sample-push-goal"] == 5  # (the fake problem has no table stops)

    def fifth_time(o, p, r):  # four failures, then a value: not given up
        for k in range(100):
            yield None if k < 4 else (f"goal-{o}-{r}-{k}",)

    late = solve(fake_problem(1, **{"sample-push-goal": fifth_time}), budget_s=20.0, give_up_after=5)
    assert late.solved and late.stats.stream_failures["sample-push-goal"] == 4
    with pytest.raises(PlanningError, match="give_up_after"):
        solve(fake_problem(1), give_up_after=0)


def test_structurally_impossible_goal_is_reported_at_once():
    problem = fake_problem(1)
    impossible = Problem(problem.domain, problem.streams, problem.stream_fns, problem.values,
                         tuple(a for a in problem.init if a.pred != "stackable"), problem.goal)
    plan = solve(impossible, budget_s=10)
    assert not plan.solved and "no task plan" in plan.reason and plan.solve_time_s < 5


@pytest.mark.parametrize("change, message", [
    (lambda p: dict(init=p.init + (Atom("levitating", ("obj_0",)),)), "levitating"),
    (lambda p: dict(init=p.init + (Atom("pose", ("ghost", "pinit0")),)), "ghost"),
    (lambda p: dict(goal=(Literal(Atom("on", ("obj_0",))),)), "arguments"),
    (lambda p: dict(stream_fns={k: v for k, v in p.stream_fns.items() if k != "sample-align"}), "sample-align"),
    (lambda p: dict(goal=()), "empty"),
])
def test_malformed_problems_raise(change, message):
    p = fake_problem(1)
    fields = dict(domain=p.domain, streams=p.streams, stream_fns=p.stream_fns, values=p.values, init=p.init, goal=p.goal)
    fields.update(change(p))
    with pytest.raises(PlanningError, match=message):
        Problem(**fields)
