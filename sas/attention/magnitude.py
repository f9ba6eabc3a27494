"""Magnitude μ_b: the top-down influence of the working memory (paper Sec. II-B).

A node's magnitude comes from its parent's and its schema's: ``μ(alive) = root_magnitude`` and
``μ(n) = μ(parent(n)) · w(schema(n)) · c(n) · awaited_gain^a(n) · (engaged_gain if n is engaged
else 1)``, where ``w`` is the configured weight of the node's task (default 1), ``c(n)`` the
product of the factors the teacher's cues raised it by
(:meth:`sas.wm.tree.WorkingMemory.raise_magnitude`, default 1), ``a(n)`` the node's awaited
depth, how many of its sibling steps wait on it in a row (:mod:`sas.wm.awaited`), and a node is
engaged once a behaviour below it has started. So μ reflects where a node sits in the task
structure and how far that task has progressed, never a constant.
"""

from __future__ import annotations

from sas.attention.config import AttentionConfig


def magnitude(
    parent_magnitude: float,
    weight: float,
    cue_factor: float,
    awaited_depth: int,
    engaged: bool,
    config: AttentionConfig,
) -> float:
    """μ(n) from μ(parent), w(schema), the cue factor c(n), the awaited depth a(n) and
    whether n is engaged."""
    gain = config.engaged_gain if engaged else 1.0
    awaited = config.awaited_gain**awaited_depth
    return parent_magnitude * weight * cue_factor * awaited * gain
