"""Fixtures shared by the robot tests: one description, Pinocchio model and IK per session."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import pytest

from sas.robot.description import RobotDescription, rodyman
from sas.robot.ik import WholeBodyIK
from sas.robot.model import RobotModel


@pytest.fixture(scope="session")
def description() -> RobotDescription:
    return rodyman()


@pytest.fixture(scope="session")
def robot(description: RobotDescription) -> RobotModel:
    return RobotModel(description)


@pytest.fixture(scope="session")
def ik(robot: RobotModel) -> WholeBodyIK:
    return WholeBodyIK(robot)


@pytest.fixture(scope="session")
def mj_model(description: RobotDescription) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(description.model_file))
