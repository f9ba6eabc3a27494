"""Every tunable of the attentional regulation in one frozen dataclass, with its defaults.

The attentional system follows the paper's Sec. II-B (after Burattini, Rossi, Caccavale and
Finzi): a behaviour ``b`` gets a stimulus ``σ_b`` (proximity of its target), an activation period
``λ_b = g(σ_b, ε_b)`` (bottom-up), a magnitude ``μ_b`` from the working memory (top-down) and an
emphasis ``e_b = μ_b / λ_b``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sas.errors import InputError


@dataclass(frozen=True)
class AttentionConfig:
    """Parameters of σ, λ = g(σ, ε) and μ; see ``docs/executive.md`` for the formulas.

    - ``distance_scale_m`` (d0, 0.25 m): σ = exp(-d / d0) for hand-to-target distance d.
    - ``period_min_s`` (λ_min, 0.05 s) and ``period_max_s`` (λ_max, 1.0 s): bounds of the period,
      λ = λ_min + (λ_max - λ_min)(1 - σ) for a waiting behaviour.
    - ``running_factor`` (0.5): the behaviour state ε scales λ by this while the behaviour runs,
      so a running behaviour keeps a shorter period (higher emphasis) and is not dithered.
    - ``weights`` (empty: every weight 1): w(schema) per task functor (``"add"``) or per ground
      task string (``"add(left,tomato)"``, which wins over the functor).
    - ``engaged_gain`` (1.5): a task whose subtree has started is more task-relevant; its
      magnitude is multiplied by this until it retires.
    - ``awaited_gain`` (2.0): a step that ``a`` of its sibling steps wait on in a row (the
      tomato, before the cheese and then the basil: ``a = 2``) has its magnitude multiplied by
      ``awaited_gain ** a``, so that what others wait on goes first (:mod:`sas.wm.awaited`);
      1 turns the cue off.
    - ``root_magnitude`` (1.0): μ of ``alive``.
    """

    distance_scale_m: float = 0.25
    period_min_s: float = 0.05
    period_max_s: float = 1.0
    running_factor: float = 0.5
    weights: tuple[tuple[str, float], ...] = ()
    engaged_gain: float = 1.5
    awaited_gain: float = 2.0
    root_magnitude: float = 1.0

    def __post_init__(self) -> None:
        positive = ("distance_scale_m", "period_min_s", "running_factor", "engaged_gain")
        for name in (*positive, "awaited_gain", "root_magnitude"):
            _positive(name, getattr(self, name))
        if not self.period_min_s <= self.period_max_s:
            raise InputError(
                f"AttentionConfig.period_max_s must be at least period_min_s "
                f"({self.period_min_s}), not {self.period_max_s}"
            )
        for key, weight in self.weights:
            _positive(f"weights[{key!r}]", weight)

    def weight(self, task: str, functor: str) -> float:
        """w(schema) of a task: its own entry, else its functor's, else 1."""
        table = dict(self.weights)
        return table.get(task, table.get(functor, 1.0))

    def to_data(self) -> dict[str, Any]:
        """Plain data for a trace header."""
        return {
            "distance_scale_m": self.distance_scale_m,
            "period_min_s": self.period_min_s,
            "period_max_s": self.period_max_s,
            "running_factor": self.running_factor,
            "weights": [[k, w] for k, w in self.weights],
            "engaged_gain": self.engaged_gain,
            "awaited_gain": self.awaited_gain,
            "root_magnitude": self.root_magnitude,
        }

    @classmethod
    def from_data(cls, data: dict[str, Any]) -> AttentionConfig:
        """Inverse of :meth:`to_data`."""
        fields = dict(data)
        fields["weights"] = tuple((str(k), float(w)) for k, w in fields.get("weights", ()))
        return cls(**fields)


def _positive(field_name: str, value: float) -> None:
    """:class:`InputError` naming ``AttentionConfig.<field_name>`` unless ``value`` > 0 (NaN is
    not)."""
    if not value > 0:
        raise InputError(f"AttentionConfig.{field_name} must be positive, not {value}")
