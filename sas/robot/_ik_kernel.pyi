"""Types of the compiled IK step (sas/robot/_ik_kernel.c); see sas.robot.ik."""

from typing import Any

def plan(arrays: tuple[Any, ...], jacobians: Any, frames: tuple[Any, ...], hands: int) -> object:
    """What the steps of one set of arms read besides q and the targets."""

def step(plan: object, q: Any, targets: tuple[tuple[Any, Any], ...]) -> None:
    """One DLS iteration, written into ``q``'s active coordinates."""
