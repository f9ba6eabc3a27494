"""Saving matplotlib figures as picture files, atomically, and as RGB arrays.

Pictures are drawn with matplotlib (a core dependency, pip-installable, no system Graphviz) on
an Agg canvas, never through pyplot, so no global figure state is kept. SVG text stays text
(``svg.fonttype = none``) so the node labels can be searched and tested.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sas.errors import InputError, SasError
from sas.io.atomic import write_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Picture formats matplotlib writes with what ``pip install sas`` brings, by file suffix.
PICTURE_FORMATS = ("png", "svg", "pdf")


def require_matplotlib() -> None:
    """Raise a :class:`SasError` saying what to install when matplotlib cannot be imported."""
    try:
        import matplotlib  # noqa: F401
    except ImportError as error:
        raise SasError(
            f"drawing SVG/PNG pictures needs matplotlib ({error}); install it with "
            "`pip install matplotlib`, or write DOT text instead (--out FILE.dot)"
        ) from error


def picture_format(path: str | os.PathLike[str], allowed: tuple[str, ...]) -> str:
    """The format named by ``path``'s suffix, or :class:`InputError` listing ``allowed``."""
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in allowed:
        choices = ", ".join(f".{name}" for name in allowed)
        raise InputError(f"cannot write {path}: the file name must end in {choices}")
    return suffix


def new_figure(width_in: float, height_in: float, dpi: float) -> Figure:
    """A figure of that size on an Agg canvas (no pyplot, no display)."""
    require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width_in, height_in), dpi=dpi)
    FigureCanvasAgg(figure)
    return figure


def figure_bytes(figure: Figure, file_format: str) -> bytes:
    """The figure encoded as ``png``, ``svg`` or ``pdf``, at the figure's own size and dpi."""
    import matplotlib

    buffer = io.BytesIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "sas"}):
        figure.savefig(buffer, format=file_format, dpi=figure.dpi, metadata=_metadata(file_format))
    return buffer.getvalue()


def save_figure(figure: Figure, path: str | os.PathLike[str]) -> None:
    """Write the figure to ``path`` (format by suffix, one of :data:`PICTURE_FORMATS`)."""
    file_format = picture_format(path, PICTURE_FORMATS)
    write_atomic(path, figure_bytes(figure, file_format))


def figure_rgb(figure: Figure) -> np.ndarray:
    """The rendered figure as an RGB array, shape (height_px, width_px, 3), uint8."""
    canvas = figure.canvas
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[attr-defined]
    return np.ascontiguousarray(rgba[:, :, :3])


def _metadata(file_format: str) -> dict[str, str | None]:
    """No creation date or version stamp: the same picture gives the same bytes."""
    if file_format == "png":
        return {"Software": None}
    if file_format == "svg":
        return {"Date": None, "Creator": None}
    return {"CreationDate": None, "Producer": None, "Creator": None}
