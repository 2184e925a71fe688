"""Static obstacles: a standing NAO-sized robot (e.g. an opponent goalkeeper in `dribble sim match`).

A static (mass 0) compound body of boxes and a sphere with the standing NAO's silhouette, from the link lengths of
dribble/core/nao_model.py: feet (sole 150 mm long: 100 mm before and 50 mm behind the ankle, nao-facts.md §4;
FOOT_HEIGHT thick), legs up to the walking hip height (motion.walking.hip_height_mm, sole to hip joints), the torso
(HIP_OFFSET_Z + NECK_OFFSET_Z = hip-to-neck 211.5 mm, 2 x SHOULDER_OFFSET_Y wide), arms hanging at the shoulders
(UPPER_ARM_LENGTH + LOWER_ARM_LENGTH + HAND_OFFSET_X) and the head. It collides with the ball and the robot like
the goal posts do; it never moves (no motors, no physics of its own: it costs the solver almost nothing). The
simulated camera does not see it (the behaviour has no obstacle perception).
"""

from __future__ import annotations

from types import ModuleType

from dribble.core import nao_model as nm

MM = 0.001
SOLE_FRONT_MM, SOLE_BACK_MM, SOLE_WIDTH_MM = 100.0, 50.0, 80.0   # nao-facts.md §4 (B-Human robotDimensions, V6)
HEAD_RADIUS_MM = 60.0      # RECON: the head's size (the NAO V6 is 574 mm tall)
LIMB_MM = 70.0             # RECON: leg and arm thickness


def static_robot(p: ModuleType, client: int, x_mm: float, y_mm: float, theta: float, hip_height_mm: float) -> int:
    """Add the obstacle standing at (x, y) (sole midpoint, field frame) facing `theta`; returns its body id."""
    boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]] = []   # (centre, half extents) mm
    foot_h = nm.FOOT_HEIGHT
    leg_y = nm.HIP_OFFSET_Y
    for side in (1.0, -1.0):
        cx = 0.5 * (SOLE_FRONT_MM - SOLE_BACK_MM)
        boxes.append(((cx, side * leg_y, 0.5 * foot_h), (0.5 * (SOLE_FRONT_MM + SOLE_BACK_MM), 0.5 * SOLE_WIDTH_MM,
                                                          0.5 * foot_h)))
        leg_len = hip_height_mm - foot_h
        boxes.append(((0.0, side * leg_y, foot_h + 0.5 * leg_len), (0.5 * LIMB_MM, 0.5 * LIMB_MM, 0.5 * leg_len)))
    torso_h = nm.HIP_TO_NECK_OFFSET
    shoulder_z = hip_height_mm + nm.HIP_OFFSET_Z + nm.SHOULDER_OFFSET_Z
    boxes.append(((0.0, 0.0, hip_height_mm + 0.5 * torso_h), (0.5 * 100.0, nm.SHOULDER_OFFSET_Y - 0.5 * LIMB_MM,
                                                               0.5 * torso_h)))
    arm = nm.UPPER_ARM_LENGTH + nm.LOWER_ARM_LENGTH + nm.HAND_OFFSET_X
    for side in (1.0, -1.0):
        boxes.append(((0.0, side * nm.SHOULDER_OFFSET_Y, shoulder_z - 0.5 * arm),
                      (0.5 * LIMB_MM, 0.5 * LIMB_MM, 0.5 * arm)))
    head_z = hip_height_mm + torso_h + HEAD_RADIUS_MM
    kinds = [p.GEOM_BOX] * len(boxes) + [p.GEOM_SPHERE]
    half = [tuple(h * MM for h in b[1]) for b in boxes] + [(0.0, 0.0, 0.0)]
    radii = [0.0] * len(boxes) + [HEAD_RADIUS_MM * MM]
    pos = [tuple(c * MM for c in b[0]) for b in boxes] + [(0.0, 0.0, head_z * MM)]
    col = p.createCollisionShapeArray(kinds, radii=radii, halfExtents=half, collisionFramePositions=pos,
                                      physicsClientId=client)
    grey = [(0.25, 0.25, 0.3, 1.0)] * len(kinds)
    vis = p.createVisualShapeArray(kinds, radii=radii, halfExtents=half, visualFramePositions=pos, rgbaColors=grey,
                                   physicsClientId=client)
    orn = p.getQuaternionFromEuler((0.0, 0.0, theta))
    return p.createMultiBody(0.0, col, vis, (x_mm * MM, y_mm * MM, 0.0), orn, physicsClientId=client)
