"""The dual-arm robot: its description, MuJoCo + Pinocchio models, whole-body IK and controllers.

Import-light on purpose: MuJoCo and Pinocchio are imported by the submodules that need them
(``sas.robot.model``, ``sas.robot.ik``, ``sas.robot.controller``), not here.
"""
