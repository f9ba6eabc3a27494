"""TALOS, a real dual-arm humanoid of the same topology, converted at run time for sas.

TALOS (PAL Robotics) has a 2-DoF torso, two 7-DoF arms with grippers and a 2-DoF head, like
RoDyMan. Its URDF and STL meshes ship in the ``example-robot-data`` PyPI package (extra
``talos``) under ``cmeel.prefix/share/example-robot-data/robots/talos_data``; there is no Python
module to import. Their licence (CC BY-NC-ND) forbids distributing derivatives, so sas never
commits a converted model: :func:`talos` converts it into a cache folder on first use:

1. the URDF with the legs removed (the base link fixed on a pedestal link), ``package://`` mesh
   paths made absolute and a ``<mujoco><compiler>`` element that keeps the visual meshes;
2. loaded by MuJoCo, then edited with ``MjSpec``: a hand frame per gripper (x approach,
   y finger closing, z = x cross y, as RoDyMan's), a head camera, gravity compensation and
   armature on every body and joint, position actuators, no robot collisions (grasping is a
   weld, as for RoDyMan), saved as MJCF, which Pinocchio loads too.

Its description (home posture, natural shoulders, torso bounds, elbow sphere) is sas's choice.
"""

from __future__ import annotations

import os
import site
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import mujoco
import numpy as np

from sas.errors import SasError
from sas.io.atomic import write_atomic
from sas.robot.description import (
    ARM_DOF,
    ArmDescription,
    ElbowSphere,
    Interval,
    RobotDescription,
    chain_joints,
    subtree_actuators,
)

#: Where the package puts TALOS, relative to a site-packages folder.
_TALOS_DATA = Path("cmeel.prefix/share/example-robot-data/robots/talos_data")
_PACKAGE_PREFIX = "package://example-robot-data/robots/talos_data/"
#: Height (m) of TALOS's base link on its pedestal: shoulders about 1.1 m above the floor.
BASE_HEIGHT_M = 0.80
#: Hand frame offset (m) from the gripper base link along its -z (between the fingertips).
TCP_OFFSET_M = 0.11
#: Version of the conversion: bump it to invalidate old caches.
CONVERSION_VERSION = 1


class TalosNotInstalledError(SasError):
    """The ``example-robot-data`` package (extra ``talos``) is not installed."""


def talos_data_folder() -> Path:
    """The installed ``talos_data`` folder; :class:`TalosNotInstalledError` if there is none."""
    roots = [*site.getsitepackages(), site.getusersitepackages(), *sys.path]
    for root in roots:
        candidate = Path(root) / _TALOS_DATA
        if (candidate / "robots" / "talos_reduced.urdf").is_file():
            return candidate
    raise TalosNotInstalledError(
        "TALOS needs the example-robot-data package: pip install 'sas[talos]'"
    )


def default_cache_folder() -> Path:
    """``$XDG_CACHE_HOME/sas/talos`` (``~/.cache/sas/talos`` by default)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "sas" / "talos"


def convert_talos(cache_folder: Path | None = None) -> Path:
    """The MJCF of the legless, fixed-base TALOS in ``cache_folder`` (converted if missing)."""
    folder = cache_folder or default_cache_folder()
    mjcf = folder / f"talos_arms_v{CONVERSION_VERSION}.xml"
    if mjcf.is_file():
        return mjcf
    folder.mkdir(parents=True, exist_ok=True)
    data = talos_data_folder()
    urdf = folder / f"talos_arms_v{CONVERSION_VERSION}.urdf"
    write_atomic(urdf, _legless_urdf(data))
    spec = mujoco.MjSpec.from_file(str(urdf))
    _prepare_spec(spec)
    spec.compile()  # fail here, not in a later user of the file
    write_atomic(mjcf, spec.to_xml())
    return mjcf


def _legless_urdf(data: Path) -> str:
    """TALOS's reduced URDF without legs, with absolute mesh paths and a MuJoCo compiler tag."""
    tree = ElementTree.parse(data / "robots" / "talos_reduced.urdf")
    robot = tree.getroot()
    for element in list(robot):
        name = element.get("name", "")
        child = element.find("child")
        is_leg = name.startswith("leg_") or (
            child is not None and child.get("link", "").startswith("leg_")
        )
        if is_leg or element.tag in ("gazebo", "transmission"):
            robot.remove(element)
    _remove_orphan_links(robot, root="base_link")
    pedestal = ElementTree.SubElement(robot, "link", {"name": "pedestal"})
    visual = ElementTree.SubElement(pedestal, "visual")
    ElementTree.SubElement(visual, "origin", {"xyz": f"0 0 {BASE_HEIGHT_M / 2 - 0.05}"})
    geometry = ElementTree.SubElement(visual, "geometry")
    ElementTree.SubElement(
        geometry, "cylinder", {"radius": "0.11", "length": str(BASE_HEIGHT_M - 0.1)}
    )
    mount = ElementTree.SubElement(robot, "joint", {"name": "pedestal_mount", "type": "fixed"})
    ElementTree.SubElement(mount, "parent", {"link": "pedestal"})
    ElementTree.SubElement(mount, "child", {"link": "base_link"})
    ElementTree.SubElement(mount, "origin", {"xyz": f"0 0 {BASE_HEIGHT_M}", "rpy": "0 0 0"})
    for mesh in robot.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith(_PACKAGE_PREFIX):
            mesh.set("filename", str(data / filename.removeprefix(_PACKAGE_PREFIX)))
    extension = ElementTree.SubElement(robot, "mujoco")
    ElementTree.SubElement(
        extension,
        "compiler",
        {
            "discardvisual": "false",
            "fusestatic": "false",
            "strippath": "false",
            "balanceinertia": "true",
        },
    )
    return ElementTree.tostring(robot, encoding="unicode")


def _remove_orphan_links(robot: ElementTree.Element, root: str) -> None:
    """Remove links (and their joints) no longer connected to ``root`` once the legs are gone."""
    children: dict[str, list[str]] = {}
    for joint in robot.iter("joint"):
        parent_tag, child_tag = joint.find("parent"), joint.find("child")
        if parent_tag is not None and child_tag is not None:
            children.setdefault(parent_tag.get("link", ""), []).append(child_tag.get("link", ""))
    connected, frontier = {root}, [root]
    while frontier:
        for link in children.get(frontier.pop(), []):
            if link not in connected:
                connected.add(link)
                frontier.append(link)
    for element in list(robot):
        child = element.find("child")
        orphan_link = element.tag == "link" and element.get("name") not in connected
        orphan_joint = (
            element.tag == "joint" and child is not None and child.get("link") not in connected
        )
        if orphan_link or orphan_joint:
            robot.remove(element)


def _prepare_spec(spec: mujoco.MjSpec) -> None:
    """Hand frames, camera, gravcomp, armature, actuators, no robot collisions."""
    spec.modelname = "talos"
    spec.option.timestep = 0.002
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.compiler.autolimits = True
    for side in ("left", "right"):
        gripper = spec.body(f"gripper_{side}_base_link")
        tcp = gripper.add_body(
            name=f"{side}_hand_tcp",
            pos=[0.0, 0.0, -TCP_OFFSET_M],
            quat=[np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0],  # x = -z, y = y, z = x of the gripper
        )
        tcp.mass = 0.001
        tcp.inertia = [1e-7, 1e-7, 1e-7]
        tcp.explicitinertial = True
    spec.body("head_2_link").add_camera(
        name="head_camera", pos=[0.1, 0.0, 0.1], xyaxes=[0, -1, 0, 0.6, 0, 0.8], fovy=70
    )
    for body in spec.bodies:
        if body.name not in ("world", "pedestal"):
            body.gravcomp = 1.0
    for geom in spec.geoms:
        geom.contype = 0
        geom.conaffinity = 0
    for joint in spec.joints:
        joint.armature = 0.05
        joint.damping = [1.0, 0.0, 0.0]
        joint.frictionloss = 0.0
        stiff = joint.name.startswith(
            ("torso", "arm_left_1", "arm_right_1", "arm_left_2", "arm_right_2")
        )
        kp = 8000.0 if stiff else 2000.0
        spec.add_actuator(
            name=joint.name,
            target=joint.name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            biastype=mujoco.mjtBias.mjBIAS_AFFINE,
            gainprm=[kp] + [0.0] * 9,
            biasprm=[0.0, -kp, -0.05 * kp] + [0.0] * 7,
            ctrlrange=list(joint.range),
            ctrllimited=True,
        )


def talos(cache_folder: Path | None = None) -> RobotDescription:
    """The description of TALOS for sas (converting the model into the cache if needed)."""
    path = convert_talos(cache_folder)
    model = mujoco.MjModel.from_xml_path(str(path))
    arms = []
    for side in ("left", "right"):
        joints = chain_joints(model, f"{side}_hand_tcp", "torso_2_link")
        if len(joints) != ARM_DOF:
            raise SasError(f"TALOS {side} arm has {len(joints)} joints, not {ARM_DOF}: {joints}")
        arms.append(
            ArmDescription(
                name=side,
                joints=joints,
                shoulder_joints=joints[:3],
                hand_body=f"{side}_hand_tcp",
                elbow_body=f"arm_{side}_4_link",
                gripper_actuators=subtree_actuators(model, f"arm_{side}_7_link", skip=joints),
                gripper_open=-1.0,
                gripper_closed=0.0,
            )
        )
    home: dict[str, float] = {}
    natural: dict[str, float] = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        posture = {1: 0.3, 2: 0.35, 3: 0.2, 4: -1.9, 5: 0.0, 6: 0.0, 7: 0.0}
        for number, angle in posture.items():
            mirrored = sign * angle if number in (1, 2, 3, 5, 6) else angle
            home[f"arm_{side}_{number}_joint"] = mirrored
            if number <= 3:
                natural[f"arm_{side}_{number}_joint"] = mirrored
    home.update(
        {"torso_1_joint": 0.0, "torso_2_joint": 0.0, "head_1_joint": 0.5, "head_2_joint": 0.0}
    )
    return RobotDescription(
        name="talos",
        model_file=path,
        arms=tuple(arms),
        torso_body="torso_2_link",
        torso_joints=chain_joints(model, "torso_2_link", "base_link"),
        head_joints=chain_joints(model, "head_2_link", "torso_2_link"),
        torso_bounds_rad={
            "torso_1_joint": Interval(-1.1, 1.1),
            "torso_2_joint": Interval(-0.2, 0.7),
        },
        home_rad=home,
        natural_shoulder_rad=natural,
        elbow_sphere=ElbowSphere(
            center_body="torso_2_link", center_offset_m=(0.0, 0.0, 0.1), radius_m=0.2
        ),
        head_camera="head_camera",
    )
