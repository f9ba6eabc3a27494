"""``sas demo`` end to end.

Slow: each demo teaches both arms and runs the whole pizza in MuJoCo (filmed), and without
``--fast`` twice more (the other executive mode, one arm); a demo takes 1-3 minutes of CPU on
the 2-core development box, too long for the default run. Run them with ``pytest -m slow
tests/experiment/test_demo.py``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest


@pytest.mark.slow
def test_the_demo_teaches_executes_and_writes_its_pictures(tmp_path: Path) -> None:
    import imageio.v3 as iio

    from sas.cli.main import main

    assert main(["demo", "--out", str(tmp_path), "--fast"]) == 0
    for name in ("learned.schema", "learned.primitives.npz", "demo.mp4", "wm.png", "gantt.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    frames = iio.imread(tmp_path / "demo.mp4")
    assert frames.shape[0] > 150  # > 15 simulated seconds at 10 frames per second
    caption = frames[0, 10:60, 10:200].astype(float)
    assert caption.std() > 20  # the arms' subtasks are written on the frames


def _table_one(output: str) -> list[str]:
    """The lines of the demo's side-by-side Table I, from its header to the paper's line."""
    lines = output.splitlines()
    start = next(i for i, line in enumerate(lines) if re.match(r"dual-arm\s+success", line))
    end = next(i for i in range(start, len(lines)) if lines[i].startswith("paper:"))
    return lines[start : end + 1]


def _row(lines: list[str], name: str) -> tuple[float, float, float]:
    """(time [s], % over the bound, gain %) of the mode row ``name``."""
    row = next(line for line in lines if line.startswith(name))
    match = re.search(r"1/1\s+([\d.]+) ± [\d.]+\s+([\d.]+) %\s+(-?[\d.]+) %$", row)
    assert match is not None, row
    time_s, over, gain = (float(g) for g in match.groups())
    return time_s, over, gain


@pytest.mark.slow
def test_the_demo_prints_both_modes_side_by_side_whichever_it_films(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The default demo films the look-ahead and runs contention alone beside it; with
    ``--no-look-ahead`` the roles swap, and the rows (deterministic runs of one scene) are the
    same, in the same order, each matching the run the demo printed for its mode."""
    from sas.cli.main import main

    assert main(["demo", "--out", str(tmp_path / "default")]) == 0
    default = capsys.readouterr().out
    assert main(["demo", "--out", str(tmp_path / "contention"), "--no-look-ahead"]) == 0
    swapped = capsys.readouterr().out

    table = _table_one(default)
    assert [line.split("  ")[0] for line in table[1:-1]] == [
        "look-ahead",
        "contention only",
        "single-arm",
    ]
    assert _table_one(swapped) == table
    filmed = re.search(r"dual-arm: done in ([\d.]+) s", default)
    other = re.search(r"both arms, contention only: done in ([\d.]+) s", default)
    alone = re.search(r"left arm alone: done in ([\d.]+) s", default)
    assert filmed and other and alone
    single_s = float(alone.group(1))
    runs = {"look-ahead": float(filmed.group(1)), "contention only": float(other.group(1))}
    for name, run_s in runs.items():
        time_s, over, gain = _row(table, name)
        assert time_s == pytest.approx(run_s, abs=0.051)
        assert over >= 0.0  # never below the lower bound
        assert gain == pytest.approx(100 * (single_s / run_s - 1), abs=0.5)
    assert re.search(r"both arms, look-ahead: done in ([\d.]+) s", swapped)
    for folder in ("default", "contention"):
        for name in ("demo.mp4", "gantt.png", "table1.png"):
            assert (tmp_path / folder / name).stat().st_size > 0, (folder, name)
