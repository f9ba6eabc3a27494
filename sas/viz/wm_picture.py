"""The working memory drawn as an SVG or PNG picture with matplotlib (no system Graphviz).

The tree is laid out left to right (:mod:`sas.viz.layout`): ``alive`` on the left, behaviours
on the right, one box per node filled by its state ε, with the same label lines as the DOT text
(:mod:`sas.viz.node_text`): releaser/postcondition truth, μ, σ, λ, e, held resources. Winners
of the last contention get a thick green border, waiting losers a dashed red one. The size
follows the tree: a column per depth as wide as its longest label, a row per leaf.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from sas.viz.contention_marks import ContentionMarks
from sas.viz.figure_io import new_figure
from sas.viz.layout import TreeLayout, tree_layout
from sas.viz.node_text import MARK_COLOURS, STATE_COLOURS, node_lines
from sas.wm.node import NodeInfo, NodeState

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FONT = "DejaVu Sans Mono"
FONT_PT = 8.0
#: Width of one monospace character and height of one text line, inches, at FONT_PT.
CHAR_IN = 0.62 * FONT_PT / 72.0
LINE_IN = 1.3 * FONT_PT / 72.0
PAD_IN = 0.08
COLUMN_GAP_IN = 0.45
ROW_GAP_IN = 0.12
MARGIN_IN = 0.25
TITLE_IN = 0.4
LEGEND_IN = 0.35


@dataclass(frozen=True)
class PictureGeometry:
    """Where everything goes, inches: column left edges and widths, row pitch, figure size."""

    column_left_in: tuple[float, ...]
    column_width_in: tuple[float, ...]
    row_pitch_in: float
    width_in: float
    height_in: float

    def size_px(self, dpi: float) -> tuple[int, int]:
        """(width, height) in pixels at ``dpi``, truncated as matplotlib's Agg canvas does."""
        return int(self.width_in * dpi), int(self.height_in * dpi)


def picture_geometry(layout: TreeLayout, labels: dict[int, list[str]]) -> PictureGeometry:
    """Column widths from the longest label line in each column, rows from the tallest box."""
    widths = [0.0] * layout.columns
    tallest = 1
    for placed in layout.nodes:
        lines = labels[placed.info.id]
        longest = max(len(line) for line in lines)
        widths[placed.column] = max(widths[placed.column], longest * CHAR_IN + 2 * PAD_IN)
        tallest = max(tallest, len(lines))
    lefts, x = [], MARGIN_IN
    for width in widths:
        lefts.append(x)
        x += width + COLUMN_GAP_IN
    pitch = tallest * LINE_IN + 2 * PAD_IN + ROW_GAP_IN
    width_in = max(x - COLUMN_GAP_IN + MARGIN_IN, legend_width_in() + 2 * MARGIN_IN)
    height_in = TITLE_IN + layout.rows * pitch + LEGEND_IN + MARGIN_IN
    return PictureGeometry(tuple(lefts), tuple(widths), pitch, width_in, height_in)


def draw_wm(
    snapshot: Sequence[NodeInfo],
    marks: ContentionMarks | None = None,
    title: str = "",
    dpi: float = 100.0,
) -> Figure:
    """A figure of the WM snapshot (save it with :func:`sas.viz.figure_io.save_figure`)."""
    marks = marks or ContentionMarks()
    layout = tree_layout(snapshot)
    labels = {p.info.id: node_lines(p.info, marks.label_of(p.info.id)) for p in layout.nodes}
    geometry = picture_geometry(layout, labels)
    figure = new_figure(geometry.width_in, geometry.height_in, dpi)
    axes = figure.add_axes((0.0, 0.0, 1.0, 1.0))
    axes.set_xlim(0.0, geometry.width_in)
    axes.set_ylim(geometry.height_in, 0.0)
    axes.set_axis_off()
    if title:
        axes.text(
            MARGIN_IN,
            TITLE_IN * 0.6,
            title,
            fontsize=FONT_PT + 3,
            family=FONT,
            va="center",
            weight="bold",
        )
    centres = {}
    for placed in layout.nodes:
        lines = labels[placed.info.id]
        top = TITLE_IN + placed.row * geometry.row_pitch_in
        height = len(lines) * LINE_IN + 2 * PAD_IN
        left = geometry.column_left_in[placed.column]
        width = geometry.column_width_in[placed.column]
        centres[placed.info.id] = (left, left + width, top + height / 2)
        _box(axes, left, top, width, height, placed.info.state, marks.mark_of(placed.info.id))
        axes.text(
            left + PAD_IN,
            top + PAD_IN,
            "\n".join(lines),
            family=FONT,
            fontsize=FONT_PT,
            va="top",
            ha="left",
            linespacing=1.3 / 1.2,
        )
    for parent, child in layout.edges:
        _, parent_right, parent_y = centres[parent]
        child_left, _, child_y = centres[child]
        middle = (parent_right + child_left) / 2
        axes.plot(
            [parent_right, middle, middle, child_left],
            [parent_y, parent_y, child_y, child_y],
            color="#777777",
            linewidth=0.8,
            zorder=0,
        )
    _legend(axes, geometry.height_in - MARGIN_IN - LEGEND_IN / 2)
    return figure


def _box(
    axes: Axes, left: float, top: float, width: float, height: float, state: NodeState, mark: str
) -> None:
    from matplotlib.patches import FancyBboxPatch

    edge, line_width, style = "#444444", 0.8, "solid"
    if mark == "won":
        edge, line_width = MARK_COLOURS[mark], 2.5
    elif mark == "waits":
        edge, line_width, style = MARK_COLOURS[mark], 2.0, "dashed"
    axes.add_patch(
        FancyBboxPatch(
            (left, top),
            width,
            height,
            boxstyle="round,pad=0,rounding_size=0.05",
            facecolor=STATE_COLOURS[state],
            edgecolor=edge,
            linewidth=line_width,
            linestyle=style,
            zorder=1,
        )
    )


def _legend_items() -> list[tuple[str, str, str]]:
    """(kind, colour, text) of each legend entry: state swatches, then contention marks."""
    items = [("state", colour, state.value) for state, colour in STATE_COLOURS.items()]
    items.append(("won", MARK_COLOURS["won"], "won last contention"))
    items.append(("waits", MARK_COLOURS["waits"], "waits (lost)"))
    return items


def _legend_step_in(text: str) -> float:
    return 0.5 + len(text) * CHAR_IN + 0.2


def legend_width_in() -> float:
    """Width of the legend line, inches."""
    return sum(_legend_step_in(text) for _, _, text in _legend_items())


def _legend(axes: Axes, y: float) -> None:
    from matplotlib.patches import Rectangle

    x = MARGIN_IN
    for kind, colour, text in _legend_items():
        if kind == "state":
            axes.add_patch(
                Rectangle(
                    (x, y - 0.07), 0.3, 0.14, facecolor=colour, edgecolor="#444444", linewidth=0.6
                )
            )
        else:
            axes.plot(
                [x, x + 0.3],
                [y, y],
                color=colour,
                linewidth=2.5,
                linestyle="solid" if kind == "won" else "dashed",
            )
        axes.text(x + 0.38, y, text, family=FONT, fontsize=FONT_PT, va="center")
        x += _legend_step_in(text)
