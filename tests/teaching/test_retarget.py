"""Eq. (1): exact values, independence from the human body and torso, and the R_s convention."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from sas.primitives.rotations import quaternion_from_matrix, rotation_about_axis
from sas.teaching.mvnx import BODY_PARTS, BodyPart, MotionCapture
from sas.teaching.retarget import RobotGeometry, retarget_arm

GEOMETRY = RobotGeometry.paper_rodyman()
COLUMN = {part: k for k, part in enumerate(BODY_PARTS)}


def _capture(
    parts: dict[BodyPart, np.ndarray], rotations: dict[BodyPart, np.ndarray]
) -> MotionCapture:
    positions = np.zeros((1, len(BODY_PARTS), 3))
    orientations = np.tile([1.0, 0.0, 0.0, 0.0], (1, len(BODY_PARTS), 1))
    for part, value in parts.items():
        positions[0, COLUMN[part]] = value
    for part, matrix in rotations.items():
        orientations[0, COLUMN[part]] = quaternion_from_matrix(matrix)
    return MotionCapture("test", 100.0, 0.0, np.zeros(1), positions, orientations)


def _arm(shoulder: np.ndarray, upper: np.ndarray, fore: np.ndarray) -> dict[BodyPart, np.ndarray]:
    elbow = shoulder + upper
    wrist = elbow + fore
    return {
        BodyPart.LEFT_SHOULDER: shoulder,
        BodyPart.LEFT_ELBOW: elbow,
        BodyPart.LEFT_WRIST: wrist,
        BodyPart.LEFT_HAND: wrist,
    }


def test_eq1_by_hand_arm_straight_forward() -> None:
    # Human arm straight forward: both unit vectors +x, so p_h = p_s + (l_a + l_fa) x.
    parts = _arm(np.array([0.0, 0.2, 1.4]), np.array([0.3, 0, 0]), np.array([0.27, 0, 0]))
    hand = retarget_arm(_capture(parts, {}), GEOMETRY, "left")
    np.testing.assert_allclose(hand.wrist_positions_m[0], [0.655, 0.1081, 0.80 + 0.254])


def test_eq1_by_hand_elbow_bent_down() -> None:
    # Upper arm straight down, forearm forward: p_h = p_s + l_a (-z) + l_fa (x).
    parts = _arm(np.array([1.0, 2.0, 1.4]), np.array([0, 0, -0.28]), np.array([0.26, 0, 0]))
    hand = retarget_arm(_capture(parts, {}), GEOMETRY, "left")
    np.testing.assert_allclose(hand.wrist_positions_m[0], [0.305, 0.1081, 1.054 - 0.350])
    # The TCP lies 0.10 m beyond the wrist along the hand's x axis (H maps MVN +y to it).
    np.testing.assert_allclose(hand.rotations[0] @ [1.0, 0, 0], [0, 1.0, 0], atol=1e-12)


vectors = (
    st.tuples(*(st.floats(-1, 1),) * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.2)
)


@given(
    upper=vectors,
    fore=vectors,
    axis=vectors,
    angle=st.floats(-np.pi, np.pi),
    scale=st.floats(0.6, 1.4),
)
def test_turning_the_human_torso_or_changing_the_body_does_not_move_the_robot_hand(
    upper: np.ndarray, fore: np.ndarray, axis: np.ndarray, angle: float, scale: float
) -> None:
    shoulder = np.array([0.0, 0.19, 1.45])
    sternum = np.array([0.0, 0.0, 1.30])
    hand_rotation = rotation_about_axis(fore, 0.7)
    base = _capture(
        {BodyPart.STERNUM: sternum, **_arm(shoulder, upper * 0.3, fore * 0.27)},
        {BodyPart.LEFT_HAND: hand_rotation},
    )
    # The whole upper body turned by Q about the sternum; the arm of another length.
    turn = rotation_about_axis(axis, angle)
    moved_shoulder = sternum + turn @ (shoulder - sternum)
    turned = _capture(
        {
            BodyPart.STERNUM: sternum,
            **_arm(moved_shoulder, scale * (turn @ upper) * 0.3, (turn @ fore) * 0.27 / scale),
        },
        {BodyPart.STERNUM: turn, BodyPart.LEFT_HAND: turn @ hand_rotation},
    )
    a = retarget_arm(base, GEOMETRY, "left")
    b = retarget_arm(turned, GEOMETRY, "left")
    np.testing.assert_allclose(b.positions_m, a.positions_m, atol=1e-9)
    np.testing.assert_allclose(b.rotations, a.rotations, atol=1e-9)


def test_the_transposed_convention_would_move_the_hand() -> None:
    """The check above discriminates: with R_s = Q_s (not Q_s^T) a turned torso moves the hand."""
    upper, fore = np.array([0.2, 0.1, -0.2]), np.array([0.2, -0.05, 0.05])
    turn = rotation_about_axis(np.array([0.0, 0.0, 1.0]), 0.6)
    sternum = np.zeros(3)
    arm = _arm(np.array([0.0, 0.2, 0.0]), turn @ upper, turn @ fore)
    turned = _capture({BodyPart.STERNUM: sternum, **arm}, {BodyPart.STERNUM: turn})
    right = retarget_arm(turned, GEOMETRY, "left").wrist_positions_m[0]
    reach = 0.35 * (turn @ upper) / np.linalg.norm(upper) + 0.305 * (turn @ fore) / np.linalg.norm(
        fore
    )
    wrong = GEOMETRY.shoulder_in_base("left") + turn @ reach
    still = retarget_arm(
        _capture({BodyPart.STERNUM: sternum, **_arm(np.array([0.0, 0.2, 0.0]), upper, fore)}, {}),
        GEOMETRY,
        "left",
    ).wrist_positions_m[0]
    np.testing.assert_allclose(right, still, atol=1e-12)
    assert np.linalg.norm(wrong - still) > 0.1


def test_geometry_from_the_shipped_robot_matches_the_paper() -> None:
    from sas.robot.description import rodyman

    read = RobotGeometry.from_robot(rodyman())
    paper = RobotGeometry.paper_rodyman()
    np.testing.assert_allclose(read.torso_in_base_m, paper.torso_in_base_m, atol=1e-9)
    for side in ("left", "right"):
        a, b = read.arm(side), paper.arm(side)
        np.testing.assert_allclose(a.shoulder_in_torso_m, b.shoulder_in_torso_m, atol=1e-9)
        np.testing.assert_allclose([a.upper_arm_m, a.forearm_m], [0.350, 0.305], atol=1e-9)
        np.testing.assert_allclose(a.wrist_in_hand_m, b.wrist_in_hand_m, atol=1e-9)
