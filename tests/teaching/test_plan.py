"""The synthetic teacher's plan: grasp approaches a robot hand can follow into a bottle."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.teaching.events import CommandKind
from sas.teaching.plan import PRE_GRASP_HEIGHT_M, plan_session
from sas.teaching.scene import teaching_scene
from sas.teaching.script import pizza_script

#: The open fingers clear a bottle by 12 mm a side; the descent must stay well inside that.
AXIS_TOLERANCE_M = 0.005
#: Heights above the bottle's centre (m) where a finger off the axis would press the cap: from
#: just below the lowest pre-grasp point down to well below the bottle's top.
_DESCENT_TOP_M = PRE_GRASP_HEIGHT_M - 0.015
_DESCENT_BOTTOM_M = 0.03


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), arm=st.sampled_from(["left", "right"]))
def test_every_grasp_descent_passes_the_bottle_axis_within_millimetres(seed: int, arm: str) -> None:
    """Across the fingers' closing direction (hand y) the hand descends onto the bottle's axis."""
    plan = plan_session(arm, pizza_script(), teaching_scene(arm, seed), seed=seed)
    hand, rotations = plan.hand_m[arm], plan.hand_rotations[arm]
    cues = [c for c in plan.commands if c.kind is CommandKind.CUE]
    closes = [c for c in plan.commands if c.kind is CommandKind.CLOSE]
    assert len(closes) == len(cues) == 4
    for cue, close in zip(cues, closes, strict=True):
        assert cue.object is not None
        start, stop = round(cue.time_s * 100), round(close.time_s * 100)
        bottle = plan.object_positions_m[cue.object][stop]
        height = hand[start:stop, 2] - bottle[2]
        above = np.flatnonzero(height >= _DESCENT_TOP_M)
        assert above.size, "the hand never rose to its pre-grasp point"
        descent = start + above[-1] + np.flatnonzero(height[above[-1] :] > _DESCENT_BOTTOM_M)
        assert descent.size > 10
        closing = rotations[descent, :, 1]
        lateral = np.abs(np.einsum("ij,ij->i", hand[descent] - bottle, closing))
        assert lateral.max() < AXIS_TOLERANCE_M, (cue.object, lateral.max())
