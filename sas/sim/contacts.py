"""Counting contacts between the two arms (the paper uses no collision avoidance: Sec. IV).

The robot model's geoms never collide with each other (contype 2, conaffinity 0), so MuJoCo
would let the arms pass through one another unnoticed. :class:`ArmContactMonitor` gives the geoms
of one arm an extra contype bit and those of the other the matching conaffinity bit, so MuJoCo's
own collision detection reports arm-against-arm contacts (and the arms push each other as solid
bodies would) while every other pair behaves as before. Each control step it counts the contacts
between the two arms; a *contact episode* is a run of consecutive steps with at least one.
The contention over the shared central area is what must keep the episodes at zero.
Given the objects' bodies, it also counts the steps and episodes of contacts between an arm and
an object no hand holds (a held object does not collide with the robot): a finger brushing a
cup it closes on counts, as does a forearm knocking over a neighbour, so these are a figure to
report, not a failure.
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

#: The collision bit used for arm-against-arm contacts (robot geoms use 2, scenery 1).
ARM_CONTACT_BIT = 4

#: A geom's side: one arm's, the other arm's, or an object's (0: anything else).
ARM_A, ARM_B, OBJECT = 1, 2, 3

#: What a contact touches (:func:`pair_kinds`): anything else, the two arms, an arm and an object.
OTHER_PAIR, ARMS_PAIR, ARM_OBJECT_PAIR = 0, 1, 2


def subtree_bodies(model: mujoco.MjModel, root_body: int) -> tuple[int, ...]:
    """Ids of ``root_body`` and every body below it."""
    found = [root_body]
    for body in range(root_body + 1, model.nbody):
        parent = int(model.body_parentid[body])
        if parent in found:
            found.append(body)
    return tuple(found)


class ArmContactMonitor:
    """Arm-against-arm contacts of a model with exactly two arms (see the module docstring).

    ``arm_roots`` maps each arm to the body id of its first link (everything below it, hand and
    fingers included, belongs to the arm).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        arm_roots: Mapping[str, int],
        object_bodies: tuple[int, ...] = (),
    ) -> None:
        if len(arm_roots) != 2:
            raise ValueError(f"contacts are counted between two arms, not {len(arm_roots)}")
        first, second = (subtree_bodies(model, root) for root in arm_roots.values())
        self.arms = tuple(arm_roots)
        self.bodies = dict(zip(self.arms, (first, second), strict=True))
        self._geoms_a = np.flatnonzero(np.isin(model.geom_bodyid, first))
        self._geoms_b = np.flatnonzero(np.isin(model.geom_bodyid, second))
        model.geom_contype[self._geoms_a] |= ARM_CONTACT_BIT
        model.geom_conaffinity[self._geoms_b] |= ARM_CONTACT_BIT
        # MuJoCo's broad phase filters on the bits of whole bodies, compiled from their geoms
        model.body_contype[list(first)] |= ARM_CONTACT_BIT
        model.body_conaffinity[list(second)] |= ARM_CONTACT_BIT
        side = np.zeros(model.ngeom, dtype=np.int64)
        side[self._geoms_a] = ARM_A
        side[self._geoms_b] = ARM_B
        side[np.isin(model.geom_bodyid, object_bodies)] = OBJECT
        self._side = side
        #: What a contact between geoms g1 and g2 is, at row g1 * ngeom + g2 (a contact's geom
        #: pair dotted with ``_strides``): one table look-up per contact, instead of the two
        #: geoms' sides looked up and combined per contact every control step.
        self._kind = pair_kinds(side).ravel()
        self._strides = np.array([model.ngeom, 1], dtype=np.int32)
        #: The last contacts' geom pairs (their bytes) and what they were: how many between the
        #: arms, which of them (a mask), whether an arm touched an object. From one physics
        #: step to the next the contacts are mostly the same pairs (objects standing on the
        #: table), and then this is all the count needs.
        self._last_pairs: tuple[bytes, int, np.ndarray | None, bool] = (b"", 0, None, False)
        self.contact_steps = 0
        self.episodes = 0
        self.max_penetration_m = 0.0
        self._touching = False
        self.object_contact_steps = 0
        self.object_episodes = 0
        self._touching_object = False

    def update(self, data: mujoco.MjData) -> int:
        """Count the arm-against-arm contacts now; returns how many there are."""
        count = 0
        objects = False
        if data.ncon:
            contact = data.contact  # a view MuJoCo builds on every read, as its fields
            geom = contact.geom
            pairs = geom.tobytes()
            if pairs != self._last_pairs[0]:  # other pairs than the last step's
                # ndarray.dot and take: the same integers as ``@`` and indexing, without their
                # dispatch
                kinds = self._kind.take(geom.dot(self._strides))
                listed = kinds.tolist()  # a few dozen at most: counted as Python numbers
                count = listed.count(ARMS_PAIR)
                mask = kinds == ARMS_PAIR if count else None
                self._last_pairs = (pairs, count, mask, ARM_OBJECT_PAIR in listed)
            _, count, mask, objects = self._last_pairs
            if mask is not None:
                depth = float(-np.min(contact.dist[mask]))
                self.max_penetration_m = max(self.max_penetration_m, depth)
        if objects:
            self.object_contact_steps += 1
            if not self._touching_object:
                self.object_episodes += 1
        self._touching_object = objects
        if count:
            self.contact_steps += 1
            if not self._touching:
                self.episodes += 1
        self._touching = count > 0
        return count


def pair_kinds(side: np.ndarray) -> np.ndarray:
    """The kind (:data:`ARMS_PAIR`, ...) of a contact between geoms i and j at ``[i, j]``, from
    each geom's side (``side``: :data:`ARM_A`, :data:`ARM_B`, :data:`OBJECT` or 0 for the rest):
    the two arms' geoms touching, in either order, or an arm's geom touching an object's."""
    first, second = side[:, None], side[None, :]
    kinds = np.full((len(side), len(side)), OTHER_PAIR, dtype=np.int64)
    arms = ((first == ARM_A) & (second == ARM_B)) | ((first == ARM_B) & (second == ARM_A))
    kinds[arms] = ARMS_PAIR
    arm = (first == ARM_A) | (first == ARM_B)
    other_arm = (second == ARM_A) | (second == ARM_B)
    kinds[(arm & (second == OBJECT)) | ((first == OBJECT) & other_arm)] = ARM_OBJECT_PAIR
    return kinds


def link_points(
    model: mujoco.MjModel, data: mujoco.MjData, bodies: tuple[int, ...], spacing_m: float = 0.05
) -> np.ndarray:
    """Points (n, 3) m along the links of ``bodies`` (an arm's subtree, root first) now: each
    body's origin and points every ``spacing_m`` on the segment to its parent's origin (the
    links are capsules between the joint origins), so a forearm counts along its length."""
    origins = data.xpos[list(bodies)]
    found = [origins]
    index = {body: k for k, body in enumerate(bodies)}
    for k, body in enumerate(bodies):
        parent = int(model.body_parentid[body])
        if parent not in index:
            continue
        start, end = origins[index[parent]], origins[k]
        count = int(np.ceil(float(np.linalg.norm(end - start)) / spacing_m))
        if count > 1:
            fractions = np.arange(1, count) / count
            found.append(start + fractions[:, None] * (end - start))
    return np.concatenate(found)
