"""Magnitude μ_b: the top-down influence of the working memory (paper Sec. II-B).

A node's magnitude comes from its parent's and its schema's: ``μ(alive) = root_magnitude`` and
``μ(n) = μ(parent(n)) · w(schema(n)) · c(n) · (engaged_gain if n is engaged else 1)``, where
``w`` is the configured weight of the node's task (default 1), ``c(n)`` the product of the
factors the teacher's cues raised it by (:meth:`sas.wm.tree.WorkingMemory.raise_magnitude`,
default 1) and a node is engaged once a behaviour below it has started. So μ reflects where a
node sits in the task structure and how far that task has progressed, never a constant.
"""

from __future__ import annotations

from sas.attention.config import AttentionConfig


def magnitude(
    parent_magnitude: float,
    weight: float,
    cue_factor: float,
    engaged: bool,
    config: AttentionConfig,
) -> float:
    """μ(n) from μ(parent), w(schema), the cue factor c(n) and whether n is engaged."""
    gain = config.engaged_gain if engaged else 1.0
    return parent_magnitude * weight * cue_factor * gain
