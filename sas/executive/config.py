"""Configuration of the executive: attention, arms, rate, retries, preemption."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from sas.attention.config import AttentionConfig
from sas.errors import InputError


@dataclass(frozen=True)
class ExecutiveConfig:
    """Tunables of the executive cycle, with their defaults.

    - ``attention``: σ, λ, μ parameters (:class:`~sas.attention.config.AttentionConfig`).
    - ``arms`` (None: every arm that both the LTM declares and the world has): the arms the
      executive may use, e.g. ``("left",)`` for a single-arm run.
    - ``rate_hz`` (100 Hz, the suit's rate): cycle rate for physical worlds; the symbolic world
      jumps from event to event instead.
    - ``max_attempts`` (3): a behaviour that ends this many times without its postcondition fails.
    - ``preemption`` (False): when True, a waiting behaviour whose emphasis exceeds that of every
      running behaviour holding one of its resources by ``preemption_margin`` (x2) stops them
      and starts instead (:mod:`sas.contention.preemption`); when False a running behaviour keeps
      its resources until it ends.
    - ``max_restarts`` (2): how often a task starts over after a fact that one of its retired
      steps made true was lost (a bottle slipped from the hand), before it fails.
    - ``keep_going`` (False): a failed part of the root task does not fail the run; the rest
      goes on where releasers allow (:attr:`sas.wm.alive.Alive.abandoned` lists what failed).
    - ``look_ahead`` (True): a free shared object that jobs on several arms need next is
      promised to the one with the shortest estimated rest of the task
      (:mod:`sas.executive.lookahead`); when False, contention alone decides who gets it.
    """

    attention: AttentionConfig = field(default_factory=AttentionConfig)
    arms: tuple[str, ...] | None = None
    rate_hz: float = 100.0
    max_attempts: int = 3
    preemption: bool = False
    preemption_margin: float = 2.0
    max_restarts: int = 2
    keep_going: bool = False
    look_ahead: bool = True

    def __post_init__(self) -> None:
        if not self.rate_hz > 0:
            raise InputError(f"ExecutiveConfig.rate_hz must be positive, not {self.rate_hz}")
        if not self.max_attempts >= 1:
            raise InputError(
                f"ExecutiveConfig.max_attempts must be at least 1, not {self.max_attempts}"
            )
        if not self.max_restarts >= 0:
            raise InputError(
                f"ExecutiveConfig.max_restarts must not be negative, not {self.max_restarts}"
            )
        if not self.preemption_margin >= 1:
            raise InputError(
                "ExecutiveConfig.preemption_margin must be at least 1, "
                f"not {self.preemption_margin}"
            )

    @property
    def period_s(self) -> float:
        """Seconds between two cycles at ``rate_hz``."""
        return 1.0 / self.rate_hz

    def to_data(self) -> dict[str, Any]:
        """Plain data for a trace header."""
        return {
            "attention": self.attention.to_data(),
            "arms": None if self.arms is None else list(self.arms),
            "rate_hz": self.rate_hz,
            "max_attempts": self.max_attempts,
            "preemption": self.preemption,
            "preemption_margin": self.preemption_margin,
            "max_restarts": self.max_restarts,
            "keep_going": self.keep_going,
            "look_ahead": self.look_ahead,
        }

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> ExecutiveConfig:
        """Inverse of :meth:`to_data`."""
        fields = dict(data)
        fields["attention"] = AttentionConfig.from_data(fields["attention"])
        if fields.get("arms") is not None:
            fields["arms"] = tuple(fields["arms"])
        return cls(**fields)
