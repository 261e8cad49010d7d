"""Recording a plan through the executor's observer sees every control step and changes nothing."""

import numpy as np
import pytest

from models import SceneConfig, build_scene
from mjx_tamp.render.plan_trace import trace_plan
from planners import build_problem, solve
from planners.tiago.executor import Executor


@pytest.fixture(scope="module")
def solved():
    scene = build_scene(SceneConfig(n_objects=1, seed=0))
    plan = solve(build_problem(scene), budget_s=30)
    assert plan.solved, plan.reason
    return scene, plan


def test_trajectory_has_every_control_step_and_execution_is_unchanged(solved):
    scene, plan = solved
    trajectory, result = trace_plan(scene, plan)
    model = scene.model()
    assert len(trajectory) == result.control_steps + 1
    assert trajectory.dt_s == pytest.approx(0.05)
    np.testing.assert_array_equal(trajectory.qpos[0], model.key("init").qpos)
    plain = Executor(scene)
    plain_result = plain.run(plan)
    assert plain_result.control_steps == result.control_steps
    np.testing.assert_array_equal(trajectory.qpos[-1], plain.data.qpos)
    adr = model.joint(f"{scene.objects[0].name}_joint").qposadr[0]
    moved_m = np.linalg.norm(trajectory.qpos[-1, adr:adr + 2] - trajectory.qpos[0, adr:adr + 2])
    assert moved_m > 0.05, "the push moved the block"
    base_moved_m = np.linalg.norm(trajectory.qpos[-1, :2] - trajectory.qpos[0, :2])
    assert base_moved_m > 0.1, "move_base drove the robot"
