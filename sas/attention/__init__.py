"""Attention: stimulus σ, period λ = g(σ, ε), magnitude μ and emphasis e = μ/λ (Sec. II-B)."""

from sas.attention.config import AttentionConfig
from sas.attention.emphasis import emphasis
from sas.attention.magnitude import magnitude
from sas.attention.period import period_s
from sas.attention.stimulus import distances_m, stimulus

__all__ = ["AttentionConfig", "distances_m", "emphasis", "magnitude", "period_s", "stimulus"]
