"""MJCF assets (TIAGo) and the scene builder. The XML ships as package data."""

from models.robot import (
    ARM_JOINTS,
    BASE_JOINTS,
    EE_SITE,
    FINGER_JOINTS,
    ROBOT_XML,
    TORSO_JOINT,
)
from models.scene import ObjectSpec, RegionSpec, Scene, SceneConfig, TableSpec, build_scene

__all__ = [
    "ARM_JOINTS",
    "BASE_JOINTS",
    "EE_SITE",
    "FINGER_JOINTS",
    "ROBOT_XML",
    "TORSO_JOINT",
    "ObjectSpec",
    "RegionSpec",
    "Scene",
    "SceneConfig",
    "TableSpec",
    "build_scene",
]
