"""Foxglove 3D-panel messages: `foxglove.FrameTransform` ("/tf") and `foxglove.SceneUpdate` ("/scene").

The JSON Schemas below are written from Foxglove's published message-schema definitions (field names and types of
FrameTransform, SceneUpdate, SceneEntity, SceneEntityDeletion, Sphere/Cube/Arrow/TextPrimitive, Pose, Vector3,
Quaternion, Color, KeyValuePair, time and duration). Foxglove recognises the panels' messages by the schema *name*
only, so the names must be exactly "foxglove.FrameTransform" and "foxglove.SceneUpdate". Primitive lists this
project never fills (cylinders, lines, triangles, models) are declared as arrays of objects.

Foxglove works in metres: positions are converted from the project's mm here, at the visualisation edge.
Frames: "field" (field frame, the fixed frame), "robot" (robot frame, estimated pose from RobotPose) and
"robot_truth" (simulator ground truth).
"""

from __future__ import annotations

import math
from typing import Optional

FRAME_TRANSFORM = "foxglove.FrameTransform"
SCENE_UPDATE = "foxglove.SceneUpdate"
MM = 1e-3

_TIME = {"type": "object", "title": "time", "properties": {
    "sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}},
    "required": ["sec", "nsec"]}
_DURATION = {"type": "object", "title": "duration", "properties": {
    "sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}},
    "required": ["sec", "nsec"]}


def _obj(title: str, description: str, props: dict) -> dict:
    return {"title": title, "description": description, "type": "object", "properties": props,
            "required": list(props)}


_NUM = {"type": "number"}
_VECTOR3 = _obj("foxglove.Vector3", "A vector in 3D space that represents a direction only",
                {"x": _NUM, "y": _NUM, "z": _NUM})
_QUATERNION = _obj("foxglove.Quaternion", "A quaternion representing a rotation in 3D space",
                   {"x": _NUM, "y": _NUM, "z": _NUM, "w": _NUM})
_POSE = _obj("foxglove.Pose", "A position and orientation for an object or reference frame in 3D space",
             {"position": _VECTOR3, "orientation": _QUATERNION})
_COLOR = _obj("foxglove.Color", "A color in RGBA format (components 0..1)",
              {"r": _NUM, "g": _NUM, "b": _NUM, "a": _NUM})
_KEY_VALUE = _obj("foxglove.KeyValuePair", "A key with its associated value",
                  {"key": {"type": "string"}, "value": {"type": "string"}})
_SPHERE = _obj("foxglove.SpherePrimitive", "A primitive representing a sphere or ellipsoid",
               {"pose": _POSE, "size": _VECTOR3, "color": _COLOR})
_CUBE = _obj("foxglove.CubePrimitive", "A primitive representing a cube or rectangular prism",
             {"pose": _POSE, "size": _VECTOR3, "color": _COLOR})
_ARROW = _obj("foxglove.ArrowPrimitive", "A primitive representing an arrow",
              {"pose": _POSE, "shaft_length": _NUM, "shaft_diameter": _NUM, "head_length": _NUM,
               "head_diameter": _NUM, "color": _COLOR})
_TEXT = _obj("foxglove.TextPrimitive", "A primitive representing a text label",
             {"pose": _POSE, "billboard": {"type": "boolean"}, "font_size": _NUM,
              "scale_invariant": {"type": "boolean"}, "color": _COLOR, "text": {"type": "string"}})
_UNUSED = {"type": "array", "items": {"type": "object"}, "description": "not used by dribble logs (always empty)"}

_ENTITY = _obj("foxglove.SceneEntity", "A visual element in a 3D scene; its primitives share one frame", {
    "timestamp": _TIME, "frame_id": {"type": "string"}, "id": {"type": "string"}, "lifetime": _DURATION,
    "frame_locked": {"type": "boolean"}, "metadata": {"type": "array", "items": _KEY_VALUE},
    "arrows": {"type": "array", "items": _ARROW}, "cubes": {"type": "array", "items": _CUBE},
    "spheres": {"type": "array", "items": _SPHERE}, "cylinders": _UNUSED, "lines": _UNUSED,
    "triangles": _UNUSED, "texts": {"type": "array", "items": _TEXT}, "models": _UNUSED})
_DELETION = _obj("foxglove.SceneEntityDeletion", "Command to remove previously published entities", {
    "timestamp": _TIME,
    "type": {"description": "0 MATCHING_ID (delete the entity with this id), 1 ALL (every entity on the topic)",
             "type": "integer", "enum": [0, 1]},
    "id": {"type": "string"}})

FRAME_TRANSFORM_SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    **_obj(FRAME_TRANSFORM, "A transform between two reference frames in 3D space", {
        "timestamp": _TIME, "parent_frame_id": {"type": "string"}, "child_frame_id": {"type": "string"},
        "translation": _VECTOR3, "rotation": _QUATERNION})}

SCENE_UPDATE_SCHEMA = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    **_obj(SCENE_UPDATE, "An update to the entities displayed in a 3D scene", {
        "deletions": {"type": "array", "items": _DELETION}, "entities": {"type": "array", "items": _ENTITY}})}


def stamp(t_ns: int) -> dict:
    sec, nsec = divmod(int(t_ns), 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def yaw_quaternion(theta: float) -> dict:
    return {"x": 0.0, "y": 0.0, "z": math.sin(theta / 2.0), "w": math.cos(theta / 2.0)}


def _pose(x_mm: float, y_mm: float, z_mm: float, theta: float = 0.0) -> dict:
    return {"position": {"x": x_mm * MM, "y": y_mm * MM, "z": z_mm * MM}, "orientation": yaw_quaternion(theta)}


def _color(r: float, g: float, b: float, a: float = 1.0) -> dict:
    return {"r": r, "g": g, "b": b, "a": a}


def frame_transform(t_ns: int, child: str, x_mm: float, y_mm: float, theta: float) -> dict:
    """field → child transform of a planar pose (field frame, mm, rad)."""
    return {"timestamp": stamp(t_ns), "parent_frame_id": "field", "child_frame_id": child,
            "translation": {"x": x_mm * MM, "y": y_mm * MM, "z": 0.0}, "rotation": yaw_quaternion(theta)}


def _entity(t_ns: int, frame_id: str, ident: str, **primitives) -> dict:
    e = {"timestamp": stamp(t_ns), "frame_id": frame_id, "id": ident, "lifetime": {"sec": 0, "nsec": 0},
         "frame_locked": True, "metadata": [], "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
         "lines": [], "triangles": [], "texts": [], "models": []}
    e.update(primitives)
    return e


def scene_update(t_ns: int, *, ball_diameter_mm: float, ball_estimate: Optional[tuple[float, float]] = None,
                 ball_truth: Optional[tuple[float, float]] = None, target: Optional[tuple[float, float]] = None,
                 label: Optional[str] = None, scoreboard: Optional[str] = None) -> dict:
    """The scene at t_ns: estimated ball (robot frame, orange), true ball (field frame, white), target (field
    frame, green cube), robot heading arrow, an optional text label (robot frame) and an optional scoreboard
    (field frame, above the centre mark: game state and score of a match)."""
    d = ball_diameter_mm
    size = {"x": d * MM, "y": d * MM, "z": d * MM}
    entities = []
    deletions = []
    if ball_estimate is not None:
        entities.append(_entity(t_ns, "robot", "ball_estimate", spheres=[
            {"pose": _pose(ball_estimate[0], ball_estimate[1], d / 2), "size": size, "color": _color(1.0, 0.5, 0.0)}]))
    else:
        deletions.append({"timestamp": stamp(t_ns), "type": 0, "id": "ball_estimate"})
    if ball_truth is not None:
        entities.append(_entity(t_ns, "field", "ball_truth", spheres=[
            {"pose": _pose(ball_truth[0], ball_truth[1], d / 2), "size": size,
             "color": _color(1.0, 1.0, 1.0, 0.6)}]))
    if target is not None:
        entities.append(_entity(t_ns, "field", "target", cubes=[
            {"pose": _pose(target[0], target[1], 50.0), "size": {"x": 0.1, "y": 0.1, "z": 0.1},
             "color": _color(0.1, 0.8, 0.1)}]))
    texts = []
    if label:
        texts.append({"pose": _pose(0.0, 0.0, 600.0), "billboard": True, "font_size": 14.0, "scale_invariant": True,
                      "color": _color(1.0, 1.0, 1.0), "text": label})
    if scoreboard:
        entities.append(_entity(t_ns, "field", "scoreboard", texts=[
            {"pose": _pose(0.0, 0.0, 1500.0), "billboard": True, "font_size": 20.0, "scale_invariant": True,
             "color": _color(1.0, 1.0, 0.3), "text": scoreboard}]))
    entities.append(_entity(t_ns, "robot", "robot", arrows=[
        {"pose": _pose(0.0, 0.0, 20.0), "shaft_length": 0.2, "shaft_diameter": 0.02, "head_length": 0.06,
         "head_diameter": 0.05, "color": _color(0.2, 0.4, 1.0)}], texts=texts))
    return {"deletions": deletions, "entities": entities}
