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
