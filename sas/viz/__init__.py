"""Seeing the executive: WM pictures (DOT, SVG, PNG), live terminal view, Gantt timelines,
video overlays and animated working memories. Display code only: nothing here changes a run."""
