"""Make the pictures of the README and the docs (``docs/images/*.png``) from real runs.

- ``pipeline.png``: the teaching and execution flows of sas, drawn with matplotlib;
- ``live.png``: the live terminal view of ``sas run --live`` at that cycle;
- ``wm.png``: the working memory of the shipped pizza in the symbolic world (seed 2) at the
  first cycle where one arm waited for the other (``sas wm``'s picture);
- ``robot_frame.png``: a frame of the learned pizza running on the simulated robot in MuJoCo,
  captioned with each arm's current subtask (what a ``--video`` shows);
- ``timeline.png``: that MuJoCo run's Gantt chart (``sas timeline``);
- ``browser.png``: the page of ``sas serve`` for the symbolic pizza's trace (seed 2) at the
  first cycle where one arm waited for the other, with the waiting node's history, screenshot
  in headless Chromium (``/usr/bin/chromium``, driven by Playwright).

The MuJoCo run uses a pizza taught to both arms by the synthetic teacher. Everything is seeded,
so the pictures only change when the code does. Run ``python docs/make_images.py`` (about a
minute), or ``python docs/make_images.py browser wm`` for some of them.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import sys
import tempfile
from pathlib import Path

import numpy as np
from rich.console import RenderableType

from sas.contention.resources import ResourceKind
from sas.executive import Executive, ExecutiveConfig, run_until_done
from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.sim.mujoco_world import MujocoWorld
from sas.sim.render import write_png
from sas.sim.video import subtask_of
from sas.teaching.teach import teach_synthetic_ltm
from sas.trace import TraceWriter, load_trace, trace_header
from sas.viz.figure_io import new_figure, save_figure
from sas.viz.gantt import draw_gantt
from sas.viz.overlay import caption_lines, overlay_text
from sas.viz.run_timeline import read_timeline
from sas.viz.trace_frames import TraceFrame, trace_frames
from sas.world.factory import WorldRequest, make_world
from sas.scene import load_scene
from sas.world.symbolic import SymbolicWorld

IMAGES = Path(__file__).resolve().parent / "images"
PIZZA = load_ltm(shipped_ltm("pizza.schema"))
SCENE = load_scene(shipped_ltm("pizza.scene.toml"))

TEACHING = (
    "MVNX recording\nor synthetic teacher",
    "retargeting\nEq. (1)",
    "whole-body IK\n(robot follows)",
    "arm managers:\nsegments FOA / NOA / grasp",
    "fit LinearDS / DMP\n+ WTA binding to the WM",
    "learned LTM\n.schema + .primitives.npz",
)
EXECUTION = (
    ".schema task",
    "parser -> LTM\n(sas check)",
    "alive allocates\nthe WM",
    "releasers, σ, λ, μ,\nemphasis e = μ/λ",
    "contention: WTA\nover arms, objects",
    "World: symbolic\nor MuJoCo robot",
)


def pipeline(path: Path) -> None:
    """Two rows of boxes and arrows: the teaching flow above the execution flow."""
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    figure = new_figure(13.0, 4.2, 100)
    axes = figure.add_axes((0, 0, 1, 1))
    axes.set_xlim(0, 13)
    axes.set_ylim(0, 4.2)
    axes.set_axis_off()
    rows = (("teaching", TEACHING, 3.0, "#d6e6f5"), ("execution", EXECUTION, 1.0, "#dff0d8"))
    for title, boxes, y, colour in rows:
        axes.text(0.15, y + 0.75, title, fontsize=12, weight="bold")
        for i, text in enumerate(boxes):
            x = 0.15 + i * 2.15
            axes.add_patch(
                FancyBboxPatch(
                    (x, y - 0.45),
                    1.85,
                    0.9,
                    facecolor=colour,
                    edgecolor="#444444",
                    boxstyle="round,pad=0,rounding_size=0.08",
                )
            )
            axes.text(x + 0.925, y, text, ha="center", va="center", fontsize=8.5)
            if i:
                axes.add_patch(
                    FancyArrowPatch(
                        (x - 0.3, y), (x, y), arrowstyle="-|>", mutation_scale=12, color="#444444"
                    )
                )
    axes.add_patch(
        FancyArrowPatch(
            (11.8, 2.55),
            (2.6, 1.45),
            arrowstyle="-|>",
            mutation_scale=12,
            color="#1a7f1a",
            linestyle="--",
            connectionstyle="arc3,rad=-0.08",
        )
    )
    axes.text(
        7.2,
        2.05,
        "a learned LTM is a task: run it on the robot",
        color="#1a7f1a",
        fontsize=9,
        ha="center",
    )
    axes.text(
        12.9,
        0.2,
        "every cycle: facts and positions back into the WM, every decision into the trace",
        fontsize=8.5,
        ha="right",
        color="#555555",
    )
    save_figure(figure, path)


def symbolic_trace(folder: Path) -> Path:
    """A trace of the shipped pizza in the symbolic world, seed 2."""
    trace_path = folder / "pizza.jsonl"
    executive = Executive(PIZZA, SymbolicWorld(SCENE, 2))
    with TraceWriter(trace_path, trace_header(executive, "symbolic", 2, SCENE)) as writer:
        writer.close(run_until_done(executive, on_report=writer.write))
    return trace_path


def first_object_wait(trace_path: Path) -> tuple[TraceFrame, int]:
    """The frame of the first cycle where an arm waited for an object, and the waiting node."""
    for frame in trace_frames(load_trace(trace_path)):
        for d in frame.decisions:
            if not d.won and d.resource is not None and d.resource.kind is ResourceKind.OBJECT:
                return frame, d.node_id
    raise RuntimeError("no arm waited for an object in the symbolic pizza")


def symbolic_wm(path: Path, folder: Path) -> None:
    """The WM picture at the first cycle where an arm waited for an object."""
    from sas.viz.wm_picture import draw_wm

    frame, _ = first_object_wait(symbolic_trace(folder))
    title = f"pizza, symbolic world, seed 2: cycle {frame.cycle}, t={frame.time_s:.2f} s"
    save_figure(draw_wm(frame.snapshot, frame.marks, title, dpi=80), path)


def browser_view(path: Path, folder: Path) -> None:
    """The page of ``sas serve`` at the first object wait, in headless Chromium."""
    from playwright.sync_api import sync_playwright

    from sas.web.chromium import CHROMIUM_PATH, HEADLESS_ARGS
    from sas.web.server import WebServer
    from sas.web.session import trace_session

    trace_path = symbolic_trace(folder)
    frame, waiting = first_object_wait(trace_path)
    label = "k => document.getElementById('cycle-label').textContent.startsWith(`cycle ${k} `)"
    with (
        WebServer(trace_session(trace_path, trace_path.name), port=0, log=lambda _: None) as server,
        sync_playwright() as playwright,
    ):
        context = playwright.chromium.launch_persistent_context(
            str(folder / "chromium"),
            executable_path=CHROMIUM_PATH,
            headless=True,
            args=list(HEADLESS_ARGS),
            viewport={"width": 1600, "height": 820},
        )
        page = context.new_page()
        page.goto(server.url)
        page.wait_for_function(label, arg=0)
        page.locator("#cycle").fill(str(frame.cycle))
        page.wait_for_function(label, arg=frame.cycle)
        page.click("#unfold")
        page.click(f'#wm .node[data-id="{waiting}"] .title')
        page.wait_for_selector("#history-events li")
        page.screenshot(path=str(path))
        context.close()


def terminal_png(path: Path, renderable: RenderableType, columns: int = 120) -> None:
    """Draw a rich renderable as a dark terminal would show it (DejaVu Sans Mono, 15 px)."""
    from matplotlib import font_manager
    from PIL import Image, ImageDraw, ImageFont
    from rich.console import Console
    from rich.terminal_theme import MONOKAI

    console = Console(width=columns, force_terminal=True, color_system="truecolor")
    lines = console.render_lines(renderable, console.options, pad=True)
    font = ImageFont.truetype(font_manager.findfont("DejaVu Sans Mono"), 15)
    cell_w, cell_h = round(font.getlength("M")), 19
    image = Image.new("RGB", (columns * cell_w + 24, len(lines) * cell_h + 24), (30, 30, 30))
    draw = ImageDraw.Draw(image)
    for row, line in enumerate(lines):
        column = 0
        for segment in line:
            red, green, blue = 220, 220, 220
            style = segment.style
            if style is not None and style.color is not None:
                red, green, blue = style.color.get_truecolor(MONOKAI)
            if style is not None and style.dim:
                red, green, blue = red // 2 + 40, green // 2 + 40, blue // 2 + 40
            draw.text(
                (12 + column * cell_w, 12 + row * cell_h),
                segment.text,
                font=font,
                fill=(red, green, blue),
            )
            column += len(segment.text)
    write_png(path, np.asarray(image))


def live_view(path: Path, folder: Path) -> None:
    """The live view of the symbolic pizza (seed 2) right after its first object contention."""
    from sas.viz.live import LiveView

    executive = Executive(PIZZA, SymbolicWorld(SCENE, 2))
    view = LiveView(executive, console=None)
    while True:
        report = executive.cycle()
        view.add(report)
        if any(
            not d.won and d.resource is not None and d.resource.kind is ResourceKind.OBJECT
            for d in report.decisions
        ):
            break
        executive.world.advance(None)
    terminal_png(path, view.renderable())


def learned_pizza(folder: Path) -> LTM:
    return load_ltm(teach_synthetic_ltm(PIZZA, parse_task("pizza"), PIZZA.arms, folder))


def subtask(task: str | None) -> str | None:
    """The subtask a running learned segment belongs to (``None`` for an idle arm)."""
    return None if task is None else subtask_of(task)


def robot_run(frame_path: Path, timeline_path: Path, folder: Path) -> None:
    """Run the learned pizza on the robot; keep the first frame after 6 s with both arms busy."""
    ltm = learned_pizza(folder)
    world = make_world("mujoco", WorldRequest(ltm, SCENE, 1))
    assert isinstance(world, MujocoWorld)
    executive = Executive(ltm, world, ExecutiveConfig())
    kept: list[np.ndarray] = []

    def capture(observed: MujocoWorld) -> None:
        running = {arm: subtask(observed.running_task(arm)) for arm in observed.arms}
        if kept or observed.time_s() < 6.0 or not all(running.values()):
            return
        frame = observed.kitchen.render(width=640, height=480)
        kept.append(overlay_text(frame, caption_lines(observed.time_s(), running)))

    world.add_observer(capture)
    trace_path = folder / "robot.jsonl"
    with TraceWriter(trace_path, trace_header(executive, "mujoco", 1, SCENE)) as writer:
        writer.close(run_until_done(executive, executive.config.period_s, on_report=writer.write))
    world.kitchen.close()
    if not kept:
        raise RuntimeError("the two arms never ran at the same time after 6 s")
    write_png(frame_path, kept[0])
    figure = draw_gantt(read_timeline(trace_path), "learned pizza on the MuJoCo robot, seed 1")
    save_figure(figure, timeline_path)


def main() -> int:
    chosen = set(sys.argv[1:]) or {"pipeline", "wm", "live", "robot", "browser"}
    IMAGES.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        if "pipeline" in chosen:
            pipeline(IMAGES / "pipeline.png")
        if "wm" in chosen:
            symbolic_wm(IMAGES / "wm.png", folder)
        if "live" in chosen:
            live_view(IMAGES / "live.png", folder)
        if "robot" in chosen:
            robot_run(IMAGES / "robot_frame.png", IMAGES / "timeline.png", folder)
        if "browser" in chosen:
            browser_view(IMAGES / "browser.png", folder)
    for name in sorted(p.name for p in IMAGES.glob("*.png")):
        print(f"docs/images/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
