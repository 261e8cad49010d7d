from experiments.bench_physics import SCENE, solver_iterations_used
from models import build_scene
from mjx_tamp.env.reference import push_actions, reference_instance


def test_solver_iterations_used_counts_every_physics_step_below_the_raised_cap():
    scene = build_scene(SCENE)
    instance = reference_instance(scene)
    used = solver_iterations_used(scene, instance, push_actions(scene, instance, 5), rollouts=2)
    assert used["physics_steps"] == 2 * 5 * 10
    assert 1 <= used["max"] <= 100
    p50, p90, p99, p999 = used["percentiles_50_90_99_99.9"]
    assert p50 <= p90 <= p99 <= p999 <= used["max"]
    assert used["fraction_over"][10] <= used["fraction_over"][4]
