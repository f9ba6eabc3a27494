"""The two-arm motion templates as the synthetic teacher performs them with both hands.

Each function draws one two-arm template (:mod:`sas.scene.templates`: ``handover``, ``lift``,
``carry``) on the two hands' :class:`~sas.teaching.hand_path.HandPath` s, which share where the
objects stand (one ``placed`` table), as a person would do it: the two hands move at the same
time, and :func:`sync` lets the one that finished first wait (holding still, drifting) for the
other, so both paths stay on one clock. While both hands hold one object the follower's hand
moves by exactly the leader's displacement, so the two keep their relative pose (the object does
not tear). Durations, via points and grips vary per seed, as in :mod:`sas.teaching.motions`.
"""

from __future__ import annotations

import math

import numpy as np

from sas.arrays import FloatArray
from sas.errors import InputError
from sas.primitives.rotations import rotation_about_axis
from sas.scene.templates import MotionTemplate
from sas.teaching.events import CommandKind
from sas.teaching.hand_path import Z_AXIS, HandPath
from sas.teaching.motions import LIFT_M

#: How far above the giver's grip the receiver's hand closes on the object, on its axis (m):
#: the two hands never meet on it (the contract of docs/teaching.md).
RECEIVER_ABOVE_M = 0.04
#: The direction both hands point in at a handover, for the right arm (x forward, y towards
#: the other arm's side; mirrored for the left): mostly sideways, each from its own side, the
#: two hands facing each other, so that neither's hand nor wrist comes over the other's (turned
#: forward, the giver's wrist lies where the receiver's hand comes in: arm-arm contacts in
#: MuJoCo).
FACING = np.array([0.3, 1.0, 0.0]) / float(np.hypot(0.3, 1.0))
#: Where a receiver waits before it closes in: this far back along its approach (m).
RECEIVER_WAIT_M = 0.10
#: How the giver's hand withdraws once it opened: back and out to its own side, level (m, for
#: the left arm; mirrored for the right), never up into the receiver's hand above it.
GIVER_AWAY_M = np.array([-0.05, 0.10, 0.0])
#: How far in from its ends (along y) each hand grips an object lifted with two hands (m).
END_GRIP_IN_M = 0.02
#: How much of the teacher's jitter a two-handed grip takes along x, y, z: a quarter across the
#: object (the open fingers straddle the shipped tray's 8 cm width with 2 mm to spare on each
#: side: a full 4 mm, or coming down from behind, brushed a long wall in MuJoCo).
ACROSS = np.array([0.25, 1.0, 1.0])


def sync(*paths: HandPath) -> None:
    """Let every path that is behind wait (hold) until all have the same length."""
    longest = max(len(path.positions) for path in paths)
    for path in paths:
        missing = longest - len(path.positions)
        if missing > 0:
            path.hold(missing / 100.0)
        while len(path.positions) < longest:  # rounding
            path.hold(0.01)


def handover(giver: HandPath, receiver: HandPath, obj: str, meet_m: FloatArray) -> None:
    """``handover``: the giver brings the held ``obj`` to ``meet_m``, its hand turned towards the
    receiver (:data:`FACING`), while the receiver comes towards it from its own side; the
    receiver closes on it :data:`RECEIVER_ABOVE_M` above the giver's grip while the giver holds
    it; then the giver opens and withdraws, level, back and out to its own side, and goes
    home."""
    if giver.held != obj:
        raise InputError(f"script: hand {obj} over while the {giver.arm} hand holds {giver.held}")
    if receiver.held is not None:
        raise InputError(
            f"script: take {obj} over while the {receiver.arm} hand holds {receiver.held}"
        )
    at = np.asarray(meet_m, dtype=float) + giver.jitter(0.01)
    keep_out = {obj}
    giving = rotation_about_axis(Z_AXIS, _facing_yaw(giver))
    giver.move(at - giver.held_offset, giving, giver.duration(1.3), keep_out)
    approach = FACING * np.array([1.0, -receiver.sign, 1.0])
    turned = rotation_about_axis(Z_AXIS, _facing_yaw(receiver))
    grip = at + np.array([0.0, 0.0, RECEIVER_ABOVE_M])
    receiver.move(grip - RECEIVER_WAIT_M * approach, turned, receiver.duration(1.2), keep_out)
    sync(giver, receiver)
    receiver.placed[obj] = giver.pose.position + giver.held_offset
    receiver.move(grip + receiver.jitter(0.003), turned, receiver.duration(0.6), keep_out)
    receiver.hold(receiver.duration(0.3))
    receiver.close_on(obj)
    receiver.hold(receiver.duration(0.3))
    sync(giver, receiver)
    giver.hold(giver.duration(0.2))
    giver.command(CommandKind.OPEN)
    giver.held = None
    giver.hold(giver.duration(0.3))
    away = giver.pose.position + GIVER_AWAY_M * np.array([1.0, giver.sign, 1.0])
    giver.move(away, giver.pose.rotation, giver.duration(0.6), keep_out)
    _home(giver, keep_out)
    sync(giver, receiver)


def _facing_yaw(path: HandPath) -> float:
    """The yaw (rad) of ``path``'s hand at a handover (:data:`FACING`), varied per seed."""
    facing = FACING * np.array([1.0, -path.sign, 1.0])
    spread = float(path.rng.uniform(-0.08, 0.08))
    return math.atan2(float(facing[1]), float(facing[0])) + spread


def lift(leader: HandPath, follower: HandPath, obj: str) -> None:
    """``lift``: both hands reach ``obj`` at its two ends (along y), line up above them, each
    pointing at the other (its fingers straddle the end, across the object's width: pointing
    forward they would lie along it, through a tray's long walls, and wedge in them once let
    go), descend and close on it, the leader first by a moment."""
    if leader.held is not None or follower.held is not None:
        raise InputError(f"script: lift {obj} with both hands while one holds something")
    centre = leader.where(obj)
    half = leader.geometry(obj).half_m
    reach_y = max(float(half[1]) - END_GRIP_IN_M, 0.0)
    leader.command(CommandKind.CUE, obj)
    for path in (leader, follower):
        path.hold(path.duration(0.4))
    grips = {}
    for path in (leader, follower):
        grip = centre + np.array([0.0, path.sign * reach_y, 0.0]) + path.jitter(0.004) * ACROSS
        rotation = rotation_about_axis(Z_AXIS, math.atan2(-path.sign, 0.0))
        grips[path.arm] = (grip, rotation)
        keep_out = path.beneath(obj)
        above = grip + np.array([0.0, path.sign * 0.02, 0.15])  # from outside its end
        path.move(above, rotation, path.duration(1.2), keep_out=keep_out)
    sync(leader, follower)
    for path in (leader, follower):
        grip, rotation = grips[path.arm]
        path.move(grip, rotation, path.duration(0.7), keep_out=path.beneath(obj))
        path.hold(path.duration(0.3))
    sync(leader, follower)
    leader.close_on(obj)
    leader.hold(0.15)
    follower.hold(0.15)
    follower.close_on(obj)
    for path in (leader, follower):
        path.hold(path.duration(0.3))
    sync(leader, follower)


def carry(leader: HandPath, follower: HandPath, target: str, template: MotionTemplate) -> None:
    """``carry``: lift the object both hold, carry it onto ``target`` (``gap_m`` above its
    top) with the follower keeping its grip, both open, withdraw and go home."""
    obj = leader.held
    if obj is None or follower.held != obj:
        raise InputError(f"script: carry onto {target} without both hands holding one object")
    keep_out = {obj, *leader.beneath(obj), *leader.beneath(target)}
    _together(leader, follower, leader.pose.position + np.array([0.0, 0.0, LIFT_M]), keep_out)
    place = leader.where(target) + leader.jitter(0.005) * np.array([1.0, 1.0, 0.0])
    place[2] = leader.top_m(target) + template.value("gap_m") + leader.half_height_m(obj)
    over = place + np.array([0.0, 0.0, 0.12])
    _together(leader, follower, over - leader.held_offset, keep_out)
    _together(leader, follower, place - leader.held_offset, keep_out)
    for path in (leader, follower):
        path.hold(path.duration(0.3))
    sync(leader, follower)
    follower.command(CommandKind.OPEN)
    follower.held = None
    leader.open_hand()
    for path in (leader, follower):
        path.hold(path.duration(0.3))
        up = path.pose.position + np.array([-0.03, path.sign * 0.03, 0.12])
        path.move(up, path.pose.rotation, path.duration(0.7), keep_out={obj, target})
        _home(path, {obj, target})
    sync(leader, follower)


def _together(leader: HandPath, follower: HandPath, goal: FloatArray, keep_out: set[str]) -> None:
    """The leader's hand to ``goal``; the follower's by the same displacement, sample by sample."""
    before = len(leader.positions)
    offset = follower.pose.position - leader.pose.position
    leader.move(goal, leader.pose.rotation, leader.duration(1.0), keep_out=keep_out)
    moved = np.array(leader.positions[before:])
    rotation = np.repeat(follower.pose.rotation[None], len(moved), 0)
    follower.trace(moved + offset, rotation)


def _home(path: HandPath, keep_out: set[str]) -> None:
    home = np.array(path.scene.home_m[path.arm])
    path.move(home + path.jitter(0.01), np.eye(3), path.duration(1.0), keep_out=keep_out)
    path.hold(path.duration(0.5))
