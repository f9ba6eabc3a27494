"""The old home of the scene model, kept only so that code written against it during this
session's parallel work still imports; the scene model is :mod:`sas.scene`. Import from there:
this module goes once every branch has moved."""

from sas.scene import (
    ActionEffect,
    Area,
    ArmSpec,
    MoveTarget,
    ObjectSpec,
    Scene,
    draw_positions,
    load_scene,
    scene_from_data,
    scene_from_text,
    scene_path_for,
    scene_sibling,
    scene_to_data,
)

__all__ = [
    "ActionEffect",
    "Area",
    "ArmSpec",
    "MoveTarget",
    "ObjectSpec",
    "Scene",
    "draw_positions",
    "load_scene",
    "scene_from_data",
    "scene_from_text",
    "scene_path_for",
    "scene_sibling",
    "scene_to_data",
]
