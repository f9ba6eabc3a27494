"""Types of the compiled IK step (sas/robot/_ik_kernel.c); see sas.robot.ik."""

from typing import Any

def step(plan: tuple[Any, ...], q: Any, hands: tuple[Any, ...], elbows: tuple[Any, ...]) -> None:
    """One DLS iteration, written into ``q``'s active coordinates."""
