"""Fixtures: a tiny planar mobile arm for the generic geometric tools, and fake stream functions
that make the real TIAGo domain solvable without geometry."""

from __future__ import annotations

import itertools

import pytest

from planners.pddl import Atom, Literal, load_domain, load_streams
from planners.problem import Problem

TWO_LINK_XML = """
<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1"/>
    <body name="base">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <geom name="base_geom" type="capsule" fromto="0 0 0.1 0 0 0.3" size="0.2"/>
      <body name="link1" pos="0 0 0.5">
        <joint name="j1" type="hinge" axis="0 0 1" range="-3 3"/>
        <geom name="l1" type="capsule" fromto="0 0 0 0.4 0 0" size="0.03"/>
        <body name="link2" pos="0.4 0 0">
          <joint name="j2" type="hinge" axis="0 0 1" range="-2.8 2.8"/>
          <geom name="l2" type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
          <site name="tip" pos="0.3 0 0"/>
        </body>
      </body>
    </body>
    <body name="wall" pos="0.55 0 0.5">
      <geom name="wall_geom" type="box" size="0.05 0.05 0.3"/>
    </body>
  </worldbody>
</mujoco>
"""
ARM_PAIRS = [("l1", "wall_geom"), ("l2", "wall_geom")]


def _repeat(fn):
    def stream(*args):
        return (fn(*args) for _ in itertools.count())
    return stream


def fake_stream_fns(**overrides):
    """Stream functions that always succeed (values are strings); `overrides` replace some."""
    counter = itertools.count()
    fns = {
        "sample-pose": _repeat(lambda o, r: (f"pose-{o}-{r}-{next(counter)}",)),
        "sample-push-goal": _repeat(lambda o, p, r: (f"goal-{o}-{r}-{next(counter)}",)),
        "sample-grasp": _repeat(lambda o: ("top",)),
        "sample-align": _repeat(lambda o, p1, p2: ("align",)),
        "inverse-kinematics": _repeat(lambda o, p, g: (f"q{next(counter)}", "grasp-traj")),
        "inverse-kinematics-at-base": _repeat(lambda o, p, g, q: ("grasp-traj",)),
        "inverse-reachable-kinematics": _repeat(lambda o, p1, p2, a: (f"q{next(counter)}", "align-traj")),
        "plan-push-motion": _repeat(lambda *args: ("push-traj",)),
        "plan-base-motion": _repeat(lambda q1, q2: ("base-traj",)),
        "test-reach-at-base": lambda *args: True,
        "test-cfree-pose-pose": lambda *args: True,
        "test-cfree-traj-pose": lambda *args: True,
    }
    fns.update(overrides)
    return fns


def fake_problem(n_objects: int, n_pushable: int = 1, **overrides) -> Problem:
    values = {"region": "region", "table": "table", "q0": "q0"}
    init = [Atom("handempty", ()), Atom("canmove", ()), Atom("bconf", ("q0",)), Atom("atbconf", ("q0",))]
    goal = []
    for i in range(n_objects):
        obj, pose = f"obj_{i}", f"pinit{i}"
        values[obj], values[pose] = obj, pose
        init += [Atom("pose", (obj, pose)), Atom("atpose", (obj, pose)), Atom("stackable", (obj, "region")),
                 Atom("supported", (obj, pose, "table"))]
        init.append(Atom("alignable" if i < n_pushable else "graspable", (obj,)))
        goal.append(Literal(Atom("on", (obj, "region"))))
    return Problem(load_domain(), load_streams(), fake_stream_fns(**overrides), values, tuple(init), tuple(goal))


@pytest.fixture
def two_link_xml() -> str:
    return TWO_LINK_XML
