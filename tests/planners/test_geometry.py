import numpy as np
import pytest

from planners.geometry.arm_motion import plan_joint_path, shortcut
from planners.geometry.base_motion import diff_drive_path, is_diff_drive_feasible, plan_base_path
from planners.geometry.collision import CollisionChecker, planning_model
from planners.geometry.frames import FACES_UP, make_T, resting_frame, rot_z, wrap_angle
from planners.geometry.ik import SiteIk
from planners.geometry.push_motion import MAX_DQ_RAD, attached_target, joint_interpolation, push_step_count
from planners.geometry.samplers import (
    footprint_half_extent, push_alignment, push_approaches, resting_size, sample_placement, top_grasps,
)
from tests.planners.conftest import ARM_PAIRS


@pytest.fixture
def checker(two_link_xml):
    return CollisionChecker(planning_model(two_link_xml, ARM_PAIRS))


def arm_qpos(checker, j1, j2):
    q = np.zeros(checker.model.nq)
    q[3:5] = j1, j2
    return q


def test_collision_checker_sees_only_the_given_pairs(checker):
    wall = checker.geom_id("wall_geom")
    checker.update(arm_qpos(checker, 0.0, 0.0))  # arm straight through the wall
    assert checker.in_collision()
    assert not checker.in_collision(ignore=frozenset({wall}))
    checker.update(arm_qpos(checker, np.pi / 2, 0.0))
    assert not checker.in_collision()
    # the base touches nothing: base-floor is not a pair
    assert checker.model.npair == len(ARM_PAIRS)


def test_ik_reaches_a_reachable_pose_and_keeps_frozen_joints(checker):
    ik = SiteIk(checker.model, "tip")
    q_goal = arm_qpos(checker, 0.9, -0.7)
    checker.update(q_goal)
    site = checker.model.site("tip").id
    T = make_T(checker.data.site_xpos[site].copy(), checker.data.site_xmat[site].reshape(3, 3).copy())
    q_start = arm_qpos(checker, 0.2, 0.3)
    q = ik.solve(q_start, T, ("j1", "j2"))
    assert q is not None
    checker.update(q)
    assert np.linalg.norm(checker.data.site_xpos[site] - T[:3, 3]) < 2e-3
    np.testing.assert_allclose(q[:3], q_start[:3], atol=1e-12)  # the base is frozen


def test_ik_step_is_minks_qp_with_the_other_joints_frozen(checker):
    """The reduced QP (free joints only, limits as bounds) takes mink's step with a DofFreezingTask."""
    import mink

    from planners.geometry.ik import IkConfig

    model, cfg = checker.model, IkConfig(max_iters=1)
    q_start = arm_qpos(checker, 2.95, 0.3)  # j1 near its limit: the bound is active
    q_start[:3] = 0.1, -0.2, 0.3
    T = make_T(np.array([0.1 + 0.6 * np.cos(3.7), -0.2 + 0.6 * np.sin(3.7), 0.5]))  # j1 would pass its limit
    ik = SiteIk(model, "tip", cfg)
    ik.solve(q_start, T, ("j1", "j2"))
    ours = ik.configuration.data.qpos.copy()

    configuration = mink.Configuration(model, q_start)
    frame = mink.FrameTask("tip", "site", position_cost=1.0, orientation_cost=cfg.orientation_cost, lm_damping=1.0)
    frame.set_target(mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(T[:3, :3]), T[:3, 3]))
    posture = mink.PostureTask(model, cost=cfg.posture_cost)
    posture.set_target(q_start)
    frozen = [model.joint(n).dofadr[0] for n in ("base_x", "base_y", "base_yaw")]
    v = mink.solve_ik(configuration, [frame, posture], cfg.dt_s, "daqp", damping=cfg.damping,
                      limits=[mink.ConfigurationLimit(model)], constraints=[mink.DofFreezingTask(model, dof_indices=frozen)])
    configuration.integrate_inplace(v, cfg.dt_s)
    assert ours[3] == pytest.approx(q_start[3] + 0.95 * (3.0 - q_start[3]))  # at mink's limit bound
    np.testing.assert_allclose(ours, configuration.q, atol=1e-9)


def test_ik_reports_unreachable_targets(checker):
    ik = SiteIk(checker.model, "tip")
    assert ik.solve(arm_qpos(checker, 0, 0), make_T(np.array([3.0, 0.0, 0.5])), ("j1", "j2")) is None


def test_rrt_connect_goes_around_the_wall(checker):
    def free(q):
        checker.update(arm_qpos(checker, *q))
        return not checker.in_collision()

    start, goal = np.array([-1.2, 0.0]), np.array([1.2, 0.0])
    path = plan_joint_path(free, start, goal, np.array([-3, -2.8]), np.array([3, 2.8]), time_limit_s=2.0, seed=1)
    assert path is not None
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1], goal)
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.05 + 1e-9
    assert all(free(q) for q in path)


def test_diff_drive_path_only_turns_in_place_or_drives_straight():
    rng = np.random.default_rng(0)
    waypoints = np.column_stack([rng.uniform(-2, 2, (6, 2)), rng.uniform(-np.pi, np.pi, 6)])
    path = diff_drive_path(waypoints)
    assert is_diff_drive_feasible(path)
    np.testing.assert_allclose(path[-1][:2], waypoints[-1][:2])
    assert not is_diff_drive_feasible(np.array([[0, 0, 0], [0, 0.1, 0.0]]))  # sideways


def test_base_path_avoids_an_obstacle_and_is_feasible():
    def free(s):
        return not (abs(s[0]) < 0.5 and abs(s[1]) < 0.8)  # a table-sized keep-out box

    start, goal = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, np.pi])
    path = plan_base_path(free, start, goal, ((-2, 2), (-2, 2)), time_limit_s=2.0, seed=0)
    assert path is not None and is_diff_drive_feasible(path) and all(free(s) for s in path)
    routed = plan_base_path(free, start, goal, ((-2, 2), (-2, 2)), via_routes=[np.array([[-1.0, 1.0], [1.0, 1.0]])])
    assert routed is not None and np.all(routed[:, 1] <= 1.0 + 1e-9)


def test_placements_lie_inside_the_area():
    rng = np.random.default_rng(0)
    size = (0.07, 0.07, 0.1)
    for _ in range(100):
        p, yaw = sample_placement(rng, size, (0.0, 0.0), (0.27, 0.27), 0.6, margin_m=0.01)
        assert np.all(np.abs(p[:2]) + footprint_half_extent(size, yaw) <= 0.135 - 0.01 + 1e-9)
        assert p[2] == pytest.approx(0.65)
    assert sample_placement(rng, (0.5, 0.5, 0.1), (0, 0), (0.27, 0.27), 0.6) is None


def test_a_box_on_any_face_splits_into_that_face_and_a_heading():
    rng = np.random.default_rng(0)
    for (axis, sign), R_rest in FACES_UP.items():
        assert np.linalg.det(R_rest) == pytest.approx(1.0)
        np.testing.assert_allclose(R_rest @ (sign * np.eye(3)[axis]), [0, 0, 1])  # that axis turned up
        for yaw in rng.uniform(-np.pi, np.pi, 4):
            R = rot_z(yaw) @ R_rest
            found, yaw_found, tilt = resting_frame(R)
            np.testing.assert_array_equal(found, R_rest)
            assert wrap_angle(yaw_found - yaw) == pytest.approx(0.0, abs=1e-9) and tilt == pytest.approx(0.0, abs=1e-6)
    c, s = np.cos(0.2), np.sin(0.2)
    leaning = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])  # 0.2 rad about x
    assert resting_frame(leaning)[2] == pytest.approx(0.2)
    np.testing.assert_allclose(resting_size((0.07, 0.08, 0.10), FACES_UP[(0, 1.0)]), [0.10, 0.08, 0.07])


def test_top_grasps_point_down_at_the_block():
    grasps = top_grasps((0.07, 0.07, 0.10), depth_m=0.03, max_width_m=0.08)
    assert len(grasps) == 4
    for T_obj_ee in grasps:
        np.testing.assert_allclose(T_obj_ee[:3, 2], [0, 0, -1], atol=1e-12)
        assert T_obj_ee[2, 3] == pytest.approx(0.05 - 0.03)
    assert top_grasps((0.07, 0.2, 0.10), 0.03, 0.08) == [] or len(top_grasps((0.07, 0.2, 0.10), 0.03, 0.08)) == 2


def test_push_alignment_is_behind_the_block_and_orthogonal_to_the_push():
    p_obj, p_goal = np.array([0.3, 0.0, 0.65]), np.array([0.0, 0.0, 0.65])
    for approach in push_approaches(np.array([-1.0, 0.0])):
        T = push_alignment(p_obj, 0.0, p_goal, (0.07, 0.07, 0.1), approach, 0.02, 0.05, 0.6)
        np.testing.assert_allclose(T[:3, 0], [-1, 0, 0], atol=1e-12)  # ee x along the push
        np.testing.assert_allclose(T[:3, 2], approach)
        assert T[0, 3] == pytest.approx(0.3 + 0.035 + 0.02) and T[2, 3] == pytest.approx(0.65)
        assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)


def test_push_motion_interpolates_within_the_action_scale():
    q0, q1 = np.zeros(7), np.full(7, 0.3)
    n = push_step_count(0.2, q1 - q0, speed_mps=0.05)
    targets = joint_interpolation(q0, q1, n)
    assert n == 80 and np.max(np.abs(np.diff(targets, axis=0))) <= MAX_DQ_RAD + 1e-12
    T = attached_target(make_T(np.array([0.1, 0.0, 0.7]), rot_z(0.3)), np.zeros(3), np.array([0.2, 0.1, 0.0]))
    np.testing.assert_allclose(T[:3, 3], [0.3, 0.1, 0.7])


def test_shortcut_keeps_the_farthest_free_waypoints_and_checks_every_row():
    def free(q):  # a disk of radius 0.5 at the origin
        return float(np.hypot(*q)) >= 0.5

    around = np.array([[-1.0, 0.0], [-1.0, 1.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])
    path = shortcut(free, around, 0.05)
    assert all(free(q) for q in path) and np.abs(np.diff(path, axis=0)).max() <= 0.05 + 1e-12
    kept = [w for w in around if np.isclose(path, w).all(axis=1).any()]
    np.testing.assert_array_equal(kept, around[[0, 2, 4]])  # (-1, 1) and (1, 1) cut off; (0, 1) needed
    assert shortcut(free, np.array([[-1.0, 0.0], [1.0, 0.0]]), 0.05) is None  # through the disk
