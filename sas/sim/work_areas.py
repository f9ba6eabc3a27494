"""Which table areas each arm works in: the paper's left, central and right areas (Sec. IV).

The paper uses no collision avoidance; instead "the executive space is divided in a left,
right and central area. The objects in the first two areas can be handled by only one arm (left
and right arm respectively), while the central area, which contains the pizza, is shared." So
while several arms work, an area named after an arm (``left``, ``right``) is that arm's own and
an area named after no arm (``central``) is shared. An arm working alone reaches every area its
scene entry lists (``reaches``): single-arm trials do the whole task on the same scenes.

A behaviour whose target stands in an area its arm may not work in is refused with the reason
(the executive then tries another alternative, e.g. the other arm's instance of the subtask).
While several arms work, an arm with nothing to do waits at its home (``homes``: the scene's
``home_m``), out of every area (:mod:`sas.execution.withdrawal`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from sas.scene import Area, Scene


@dataclass(frozen=True)
class WorkAreas:
    """The areas of the table and, per arm, the names of those it works in and the hand
    position (3,) m it waits at while idle among several arms (``None``: it stays put)."""

    areas: Mapping[str, Area]
    reaches: Mapping[str, tuple[str, ...]]
    homes: Mapping[str, tuple[float, float, float]] = field(default_factory=dict)

    @classmethod
    def of_scene(cls, scene: Scene, arms: tuple[str, ...]) -> WorkAreas:
        """The work areas of ``arms`` working together on ``scene`` (module docstring)."""
        reaches: dict[str, tuple[str, ...]] = {}
        homes: dict[str, tuple[float, float, float]] = {}
        for arm in arms:
            if len(arms) > 1 and arm in scene.arms:
                homes[arm] = scene.arms[arm].home_m
            listed = scene.arms[arm].reaches if arm in scene.arms else tuple(scene.areas)
            if len(arms) > 1:
                listed = tuple(a for a in listed if a == arm or a not in scene.arms)
            reaches[arm] = listed
        return cls(scene.areas, reaches, homes)

    def refusal(self, arm: str, name: str, position_m: np.ndarray) -> str:
        """Why ``arm`` may not work at object ``name`` at ``position_m`` (3,); empty if it may
        (also outside every area: only the areas are divided)."""
        for area in self.areas.values():
            if area.contains(position_m):
                if area.name in self.reaches.get(arm, ()):
                    return ""
                return (
                    f"the {name} stands in the {area.name} area, which the {arm} arm does not "
                    f"work in while {len(self.reaches)} arms work "
                    f"({arm}: {', '.join(self.reaches.get(arm, ())) or 'no area'})"
                )
        return ""

    def home(self, arm: str) -> tuple[float, float, float] | None:
        """Where ``arm``'s hand waits while it has nothing to do; ``None``: where it is."""
        return self.homes.get(arm)

    def shared(self) -> tuple[Area, ...]:
        """The areas every arm works in while several do (the central one); none for one arm."""
        if len(self.reaches) < 2:
            return ()
        common = set.intersection(*(set(names) for names in self.reaches.values()))
        return tuple(area for name, area in self.areas.items() if name in common)
