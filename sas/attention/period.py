"""Activation period λ_b = g(σ_b, ε_b): the bottom-up regulation (paper Sec. II-B).

In the attentional systems the paper builds on, each behaviour is activated periodically and
its period shrinks as its stimulus grows. Here
``g(σ, ε) = (λ_min + (λ_max - λ_min)(1 - σ)) · f(ε)`` with ``f(running) = running_factor`` and
``f(waiting) = 1``: positive, between ``λ_min · f`` at σ = 1 and ``λ_max · f`` as σ → 0.
"""

from __future__ import annotations

import numpy as np

from sas.attention.config import AttentionConfig


def period_s(stimulus: np.ndarray, running: np.ndarray, config: AttentionConfig) -> np.ndarray:
    """λ = g(σ, ε) in seconds for stimuli σ (shape (n,)) and running flags ε (shape (n,), bool)."""
    base: np.ndarray = np.subtract(1.0, stimulus, out=np.empty(np.shape(stimulus)))
    base *= config.period_max_s - config.period_min_s
    base += config.period_min_s
    return np.multiply(base, config.running_factor, out=base, where=running)
