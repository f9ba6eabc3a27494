"""The paper's secondary IK tasks, run in the null space of the hands' task (Section III-A).

One task per module: :mod:`torso_bounds` (torso joints kept inside bounds),
:mod:`shoulder_posture` (shoulders near a natural orientation) and :mod:`elbow_sphere` (elbows
kept outside a sphere centred on the torso), and one the paper does not list,
:mod:`joint_range` (arm joints kept off their limits). Each gives a desired joint velocity over the
active coordinates and, at a solution, the ways it does not hold.
"""
