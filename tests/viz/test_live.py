"""The live view of a run: what it shows, how often it redraws, and the folding of idle trees."""

from __future__ import annotations

import io
import itertools

from rich.console import Console

from sas.executive import Executive, run_until_done
from sas.executive.timeline import Timeline
from sas.ltm import load_ltm
from sas.resources import shipped_ltm
from sas.scene import load_scene
from sas.viz.live import LiveView, folded, live_observer
from sas.viz.trace_frames import TraceFrame
from sas.wm.node import NodeState
from sas.world.factory import WorldRequest, make_world


def pizza_executive(seed: int = 2) -> Executive:
    ltm = load_ltm(shipped_ltm("pizza.schema"))
    scene = load_scene(shipped_ltm("pizza.scene.toml"))
    return Executive(ltm, make_world("symbolic", WorldRequest(ltm, scene, seed)))


def console() -> tuple[Console, io.StringIO]:
    out = io.StringIO()
    return Console(file=out, force_terminal=True, width=160, color_system=None), out


def test_view_shows_arms_tree_and_decisions() -> None:
    executive = pizza_executive()
    screen, out = console()
    timeline = Timeline()
    with LiveView(executive, timeline.add, screen) as view:
        view.add(executive.cycle())
        text = _render(view)
        assert "cycle 0" in text and "left" in text and "right" in text
        assert "subtask(left,take," in text and "[running]" in text and "e=" in text
        assert " won " in text
        result = run_until_done(executive, None, on_report=view.add)
    assert result.status.value == "done"
    assert timeline.entries, "the view passed every report on"
    assert "done" in out.getvalue()


def _render(view: LiveView) -> str:
    screen, out = console()
    screen.print(view.renderable())
    return out.getvalue()


def test_redraws_are_throttled_by_wall_time() -> None:
    frozen, _ = console()
    executive = pizza_executive()
    with LiveView(executive, console=frozen, clock=lambda: 0.0) as slow:
        run_until_done(executive, None, on_report=slow.add)
    ticks = itertools.count()
    moving, _ = console()
    executive = pizza_executive()
    with LiveView(executive, console=moving, clock=lambda: float(next(ticks))) as fast:
        run_until_done(executive, None, on_report=fast.add)
    assert slow.redraws == 3, "first cycle, last cycle, closing"
    assert fast.redraws == executive.cycles + 1


def test_disabled_view_is_the_plain_observer() -> None:
    executive = pizza_executive()
    timeline = Timeline()
    with live_observer(executive, False, timeline.add) as observe:
        assert observe == timeline.add


def test_folding_hides_subtrees_of_allocated_nodes(pizza_frames: list[TraceFrame]) -> None:
    for frame in pizza_frames:
        shown, hidden = folded(frame.snapshot)
        ids = {info.id for info in shown}
        assert len(shown) + hidden == len(frame.snapshot)
        by_id = {info.id: info for info in frame.snapshot}
        for info in frame.snapshot:
            if info.parent is None:
                assert info.id in ids
                continue
            parent = by_id[info.parent]
            visible = parent.id in ids and parent.state in (NodeState.ENABLED, NodeState.RUNNING)
            assert (info.id in ids) == visible
        for info in frame.snapshot:
            if info.state is NodeState.RUNNING:
                assert info.id in ids, "running nodes are never folded"
