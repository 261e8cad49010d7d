"""Names in the TIAGo MJCF (models/tiago.xml) that the rest of the project relies on."""

from pathlib import Path

ROBOT_XML = Path(__file__).with_name("tiago.xml")

BASE_JOINTS = ("base_x", "base_y", "base_yaw")  # [m], [m], [rad]; planar, position-servoed
TORSO_JOINT = "torso_lift_joint"  # [m], 0..0.35
ARM_JOINTS = tuple(f"arm_{i}_joint" for i in range(1, 8))  # [rad]
FINGER_JOINTS = ("gripper_left_finger_joint", "gripper_right_finger_joint")  # [m], 0 closed..0.045 open
EE_SITE = "ee"  # between the finger pads; z = approach axis, y = opening axis

# Robot geoms that take part in contact (explicit pairs, see models/scene.py).
GRIPPER_GEOMS = ("finger_left_collision", "finger_right_collision", "palm_collision")
ARM_CONTACT_GEOMS = GRIPPER_GEOMS + ("wrist_collision", "forearm_collision")
BASE_GEOM = "base_collision"

HOME_KEY = "home"
