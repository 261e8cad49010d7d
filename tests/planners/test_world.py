import numpy as np

from models import SceneConfig, build_scene
from planners.tiago.values import BaseConf
from planners.tiago.world import FINGERS_OPEN_M, TiagoWorld


def test_base_ok_shortcut_agrees_with_the_collision_query_near_the_table():
    world = TiagoWorld(build_scene(SceneConfig(seed=0)))
    assert world._base_cut_m is not None
    rng = np.random.default_rng(0)
    table = world.scene.table
    half = 0.5 * np.asarray(table.size_xy)
    answers = []
    for _ in range(400):  # bases within 10 cm of the distance where the capsule touches the table
        side = rng.integers(4)
        t = rng.uniform(-1.0, 1.0)
        d = 0.27 + rng.uniform(-0.1, 0.1)
        xy = {0: (half[0] + d, t * half[1]), 1: (-half[0] - d, t * half[1]),
              2: (t * half[0], half[1] + d), 3: (t * half[0], -half[1] - d)}[int(side)]
        xy_yaw, torso = np.array([*xy, rng.uniform(-np.pi, np.pi)]), rng.uniform(*world.torso_range)
        exact = world.robot_ok(BaseConf(*xy_yaw, torso), world.home_arm, FINGERS_OPEN_M)
        assert world.base_ok(xy_yaw, torso) == exact
        answers.append(exact)
    assert 0.2 < np.mean(answers) < 0.8  # both answers occur


def test_bases_skipped_along_a_ray_are_all_refused_and_the_next_is_clear_of_the_cut():
    world = TiagoWorld(build_scene(SceneConfig(seed=0)))
    rng = np.random.default_rng(1)
    table = world.scene.table
    for _ in range(50):  # rays from points on the table top, as the base sampler casts them
        origin = np.asarray(table.center_xy) + rng.uniform(-0.45, 0.45, 2) * np.asarray(table.size_xy)
        psi = rng.uniform(-np.pi, np.pi)
        u = np.array([np.cos(psi), np.sin(psi)])
        r_blocked = world.base_blocked_along(origin, u, 0.3, 1.2)
        assert 0.3 <= r_blocked <= 1.2 or r_blocked == 0.3 - 1.0
        for r in np.linspace(0.3, r_blocked, 20) if r_blocked >= 0.3 else ():
            assert not world.base_ok(np.array([*(origin + r * u), psi + np.pi]), world.torso_range[1])
        if r_blocked < 1.2:
            xy = origin + (r_blocked + 1e-6) * u
            assert world.table_distance_xy(xy[0], xy[1]) >= world._base_cut_m
