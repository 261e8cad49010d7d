<!--
  TIAGo mobile manipulator for mjx_tamp, written for MJX (impl jax).

  Kinematics (body offsets, joint axes and limits, link masses) follow the published TIAGo model
  (PAL Robotics; MuJoCo Menagerie pal_tiago). Geometry is primitives only: capsules for the arm,
  capsule fingers, a capsule base. No geom collides by contype/conaffinity (all 0); the scene builder
  adds the few explicit <pair>s that matter (gripper/forearm vs blocks and table, blocks vs table and
  each other, base vs table), which keeps MJX's contact set small and static.

  Base: planar joints base_x, base_y [m] and base_yaw [rad] driven by position servos. The planner only
  commands differential-drive-feasible paths (turn in place, drive straight). The yaw servo has no
  control range: the executor keeps its target continuous, so it grows past a full turn over a long
  plan (a range of one turn each way had clipped it, and the base stopped facing its goal). Torso,
  arm and fingers have position servos (kp after the TIAGo position controllers) and gravity
  compensation, as the real robot's controllers provide. Arm joints carry armature 0.1 kg m^2
  (reflected motor inertia).

  Solver: Newton, at most 10 iterations per physics step. On push rollouts MuJoCo C needs up to 9 to
  reach its tolerance of 1e-8 (99 % of steps need 7 or fewer). With 4 the contact solve stopped short,
  and push verdicts moved with MJX's batch shape (experiments/BENCHMARKS.md, "The noise floor of a
  push rate").
-->
<mujoco model="tiago_mjx_tamp">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast" solver="Newton" iterations="10" ls_iterations="8"
          cone="pyramidal" jacobian="dense">
    <flag eulerdamp="disable"/>
  </option>

  <default>
    <geom contype="0" conaffinity="0" density="0" group="1"/>
    <default class="visual">
      <geom group="2" mass="0"/>
    </default>
    <default class="link">
      <geom type="capsule" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="arm">
      <joint damping="10" armature="0.1"/>
      <position kp="3000" dampratio="1"/>
    </default>
    <default class="wrist">
      <joint damping="1" armature="0.1"/>
      <position kp="500" dampratio="1"/>
    </default>
    <default class="finger">
      <joint type="slide" range="0 0.045" damping="80" armature="0.1"/>
      <position kp="1000" dampratio="1" ctrlrange="0 0.045"/>
      <geom type="capsule" size="0.008" rgba="0.05 0.05 0.05 1"/>
    </default>
  </default>

  <worldbody>
    <body name="base_link" pos="0 0 0" gravcomp="0">
      <joint name="base_x" type="slide" axis="1 0 0" damping="50"/>
      <joint name="base_y" type="slide" axis="0 1 0" damping="50"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" damping="20"/>
      <inertial pos="-0.01 -0.002 0.131" mass="47.112" diaginertia="0.9 0.9 1.1"/>
      <geom name="base_collision" type="capsule" fromto="0 0 0.14 0 0 0.16" size="0.27" group="3"/>
      <geom class="visual" type="cylinder" size="0.27 0.14" pos="0 0 0.15" rgba="1 1 1 1"/>
      <geom class="visual" type="box" size="0.09 0.1 0.275" pos="-0.062 0 0.5685" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="box" size="0.03 0.06 0.02" pos="0.2 0 0.29" rgba="1 0.49 0 1"/>
      <site name="base_frame" pos="0 0 0" size="0.01" group="3"/>

      <body name="torso_lift_link" pos="-0.062 0 0.8885" gravcomp="1">
        <joint name="torso_lift_joint" type="slide" axis="0 0 1" range="0 0.35" damping="2000"/>
        <inertial pos="0.04361 -0.00116 -0.17334" mass="6.281737" diaginertia="0.25 0.24 0.09"/>
        <geom class="visual" type="box" size="0.11 0.13 0.09" pos="0.03 0 -0.08" rgba="1 1 1 1"/>
        <!-- Head: fixed (no joints) and visual; camera as on the real robot. -->
        <body name="head_link" pos="0.187 0 0.098">
          <inertial pos="0.05 0 0" mass="1.509" diaginertia="0.006 0.005 0.004"/>
          <geom class="visual" type="box" size="0.07 0.1 0.07" pos="0.03 0 0.05" rgba="1 1 1 1"/>
          <camera name="head_camera" pos="0.11 0 0.05" xyaxes="0 -1 0 0.5 0 0.866" fovy="45.5"/>
        </body>

        <body name="arm_1_link" pos="0.15505 0.014 -0.151" quat="1 0 0 -1" gravcomp="1">
          <joint name="arm_1_joint" class="arm" range="0 2.74889"/>
          <geom name="arm_1_collision" class="link" fromto="0 0 0 0.125 0.0195 -0.031" size="0.055" mass="1.56343"/>
          <body name="arm_2_link" pos="0.125 0.0195 -0.031" quat="1 1 0 0" gravcomp="1">
            <joint name="arm_2_joint" class="arm" range="-1.5708 1.09083"/>
            <geom name="arm_2_collision" class="link" fromto="0 0 0 0.0895 0 -0.0015" size="0.05" mass="1.8004"/>
            <body name="arm_3_link" pos="0.0895 0 -0.0015" quat="0.5 -0.5 -0.5 0.5" gravcomp="1">
              <joint name="arm_3_joint" class="arm" range="-3.53429 1.5708"/>
              <geom name="arm_3_collision" class="link" fromto="0 0 0 -0.02 -0.027 -0.222" size="0.05" mass="1.8"/>
              <body name="arm_4_link" pos="-0.02 -0.027 -0.222" quat="0.5 -0.5 -0.5 -0.5" gravcomp="1">
                <joint name="arm_4_joint" class="arm" range="-0.392699 2.35619"/>
                <geom name="forearm_collision" class="link" fromto="0 0 0 -0.162 0.02 0.027" size="0.045" mass="1.4327"/>
                <body name="arm_5_link" pos="-0.162 0.02 0.027" quat="1 0 -1 0" gravcomp="1">
                  <joint name="arm_5_joint" class="wrist" range="-2.0944 2.0944"/>
                  <geom name="wrist_collision" class="link" fromto="0 0 0.02 0 0 0.15" size="0.04" mass="0.935914" rgba="0.9 0.9 0.9 1"/>
                  <body name="arm_6_link" pos="0 0 0.15" quat="0.5 -0.5 -0.5 -0.5" gravcomp="1">
                    <joint name="arm_6_joint" class="wrist" range="-1.41372 1.41372"/>
                    <geom class="link" type="sphere" size="0.035" mass="0.302758" rgba="0.9 0.9 0.9 1"/>
                    <body name="arm_7_link" quat="0.5 0.5 0.5 0.5" gravcomp="1">
                      <joint name="arm_7_joint" class="wrist" range="-2.0944 2.0944"/>
                      <!-- Palm: flange and gripper body along +z (the approach axis). -->
                      <geom name="palm_collision" class="link" fromto="0 0 0.045 0 0 0.1" size="0.035" mass="1.00276" rgba="0.9 0.9 0.9 1"/>
                      <geom class="visual" type="box" size="0.025 0.055 0.012" pos="0 0 0.108" rgba="0.05 0.05 0.05 1"/>
                      <!-- Fingers slide apart along +y (left) and -y (right); 0 = closed, 0.045 m = open. -->
                      <body name="gripper_left_finger_link" pos="0 0 0.115" gravcomp="1">
                        <joint name="gripper_left_finger_joint" class="finger" axis="0 1 0"/>
                        <geom name="finger_left_collision" class="finger" fromto="0 0.008 0.012 0 0.008 0.11" mass="0.107001"/>
                      </body>
                      <body name="gripper_right_finger_link" pos="0 0 0.115" gravcomp="1">
                        <joint name="gripper_right_finger_joint" class="finger" axis="0 -1 0"/>
                        <geom name="finger_right_collision" class="finger" fromto="0 -0.008 0.012 0 -0.008 0.11" mass="0.107001"/>
                      </body>
                      <!-- End-effector frame: between the finger pads; z = approach, y = opening. -->
                      <site name="ee" pos="0 0 0.185" size="0.008" rgba="1 0 0 1" group="3"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="base_x" joint="base_x" kp="100000" kv="6000" ctrlrange="-2.5 2.5"/>
    <position name="base_y" joint="base_y" kp="100000" kv="6000" ctrlrange="-2.5 2.5"/>
    <position name="base_yaw" joint="base_yaw" kp="20000" kv="800"/>
    <position name="torso_lift_joint" joint="torso_lift_joint" kp="30000" dampratio="1" ctrlrange="0 0.35"/>
    <position name="arm_1_joint" joint="arm_1_joint" class="arm" ctrlrange="0 2.74889"/>
    <position name="arm_2_joint" joint="arm_2_joint" class="arm" ctrlrange="-1.5708 1.09083"/>
    <position name="arm_3_joint" joint="arm_3_joint" class="arm" ctrlrange="-3.53429 1.5708"/>
    <position name="arm_4_joint" joint="arm_4_joint" class="arm" ctrlrange="-0.392699 2.35619"/>
    <position name="arm_5_joint" joint="arm_5_joint" class="wrist" ctrlrange="-2.0944 2.0944"/>
    <position name="arm_6_joint" joint="arm_6_joint" class="wrist" ctrlrange="-1.41372 1.41372"/>
    <position name="arm_7_joint" joint="arm_7_joint" class="wrist" ctrlrange="-2.0944 2.0944"/>
    <position name="gripper_left_finger_joint" joint="gripper_left_finger_joint" class="finger"/>
    <position name="gripper_right_finger_joint" joint="gripper_right_finger_joint" class="finger"/>
  </actuator>

  <keyframe>
    <!-- Arm tucked as TIAGo's 'home' posture; torso at 0.15 m; gripper open. -->
    <key name="home"
         qpos="-1 0 0 0.15 0.2 -1.34 -0.2 1.94 -1.57 1.37 0 0.04 0.04"
         ctrl="-1 0 0 0.15 0.2 -1.34 -0.2 1.94 -1.57 1.37 0 0.04 0.04"/>
  </keyframe>
</mujoco>
