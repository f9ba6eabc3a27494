"""``sas teach`` as a user runs it: synthetic and recorded demonstrations, bad input exits 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.ltm.checks import check
from sas.ltm.learned import sidecar_path
from sas.ltm.loader import load_files
from sas.resources import shipped_ltm


def test_synthetic_one_arm_then_the_other_on_top(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    left = tmp_path / "left.schema"
    assert main(["teach", "--synthetic", "--arms", "left", "--out", str(left)]) == 0
    out = capsys.readouterr().out
    assert "add(left,tomato): 7 segments (3 NOA), 2 grasping actions" in out
    assert "subtask(left,take,tomato)" in out
    assert left.is_file() and sidecar_path(left).is_file()
    both = tmp_path / "both.schema"
    status = main(
        ["teach", "--synthetic", "--arms", "right", "--seed", "3", "--ltm", str(left),
         "--out", str(both)]
    )  # fmt: skip
    assert status == 0
    _, diagnostics = check(load_files([both]))
    assert diagnostics == []
    text = both.read_text(encoding="utf-8")
    assert "primitive(segment(subtask(left,take,tomato),1)" in text
    assert "primitive(segment(subtask(right,take,tomato),1)" in text


def test_recorded_demonstration_with_its_scene(tmp_path: Path) -> None:
    demos = tmp_path / "demos"
    first = tmp_path / "first.schema"
    args = ["teach", "--synthetic", "--arms", "left", "--keep-demos", str(demos)]
    assert main([*args, "--out", str(first)]) == 0
    again = tmp_path / "again.schema"
    status = main(
        ["teach", "--task", "pizza", "--arm", "left",
         "--demo", str(demos / "synthetic_left_0.mvnx"),
         "--events", str(demos / "synthetic_left_0.events.jsonl"),
         "--scene", str(demos / "synthetic_left_0.scene.json"), "--out", str(again)]
    )  # fmt: skip
    assert status == 0
    # The same demonstration gives the same learned subtasks (only the header differs).
    strip = [line for line in again.read_text().splitlines() if not line.startswith("%")]
    assert strip == [line for line in first.read_text().splitlines() if not line.startswith("%")]


def _bad_events(tmp_path: Path) -> Path:
    path = tmp_path / "bad.events.jsonl"
    path.write_text(
        '{"format": "sas-teaching-events", "version": 1}\n'
        '{"time_s": 0.5, "kind": "close", "arm": "middle"}\n',
        encoding="utf-8",
    )
    return path


def test_an_event_for_an_unknown_arm_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    demo = Path(__file__).parent / "data" / "xsens_23_segments_60hz.mvnx"
    out = tmp_path / "learned.schema"
    status = main(
        ["teach", "--arm", "left", "--demo", str(demo), "--events", str(_bad_events(tmp_path)),
         "--out", str(out)]
    )  # fmt: skip
    assert status == 2
    err = capsys.readouterr().err
    assert "bad.events.jsonl:2: unknown arm 'middle'" in err
    assert "Traceback" not in err
    assert not out.exists() and not sidecar_path(out).exists()


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "give --arm, --demo and --events"),
        (["--synthetic", "--arms", "middle"], "unknown arm 'middle'"),
        (["--synthetic", "--demo", "x.mvnx"], "drop --demo"),
        (["--synthetic", "--radius", "0"], "--radius: must be a finite number in (0, 1]"),
    ],
)
def test_usage_mistakes_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    try:
        status = main(["teach", *extra, "--out", str(tmp_path / "x.schema")])
    except SystemExit as usage:  # argparse's usage errors
        status = int(usage.code or 0)
    assert status == 2
    assert message in capsys.readouterr().err


def test_a_missing_demonstration_file_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(
        ["teach", "--arm", "left", "--demo", str(tmp_path / "none.mvnx"), "--events",
         str(_bad_events(tmp_path)), "--out", str(tmp_path / "x.schema")]
    )  # fmt: skip
    assert status == 2
    assert "none.mvnx: cannot read" in capsys.readouterr().err


def test_the_synthetic_teacher_sets_the_table_from_the_tasks_scene(tmp_path: Path) -> None:
    """Without --scene the teacher takes its layout from the task's .scene.toml (here the
    pizza's, with the left arm's tomato moved 3 cm), not from a layout of its own."""
    from sas.resources import shipped_ltm
    from sas.teaching.scene import read_scene

    task = tmp_path / "mine.schema"
    task.write_bytes(shipped_ltm("pizza.schema").read_bytes())
    scene = shipped_ltm("pizza.scene.toml").read_text(encoding="utf-8")
    moved = scene.replace("tomato = [0.34, 0.43]", "tomato = [0.37, 0.43]")
    assert moved != scene
    (tmp_path / "mine.scene.toml").write_text(moved, encoding="utf-8")
    demos = tmp_path / "demos"
    status = main(
        ["teach", "--synthetic", "--ltm", str(task), "--arms", "left",
         "--script", "take tomato, pour on pizza, put it back", "--keep-demos", str(demos),
         "--out", str(tmp_path / "learned.schema")]
    )  # fmt: skip
    assert status == 0
    x, y, _ = read_scene(demos / "synthetic_left_0.scene.json").objects["tomato"]
    assert abs(x - 0.37) <= 0.015 and abs(y - 0.43) <= 0.015
    assert (tmp_path / "learned.scene.toml").read_text(encoding="utf-8") == moved


def test_without_task_the_ltm_s_top_level_task_is_taught(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--task`` defaults to the file's own top-level task (as ``sas run``'s does), not the
    pizza: the shipped tidy task is taught without naming it."""
    from sas.resources import shipped_ltm

    out = tmp_path / "tidy.schema"
    status = main(
        ["teach", "--synthetic", "--ltm", str(shipped_ltm("tidy.schema")), "--arms", "left",
         "--out", str(out)]
    )  # fmt: skip
    assert status == 0, capsys.readouterr().err
    assert "primitive(segment(subtask(left,put,red,base),1)" in out.read_text(encoding="utf-8")


def test_the_two_arm_task_is_taught_with_both_hands_and_passes_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ltm = shipped_ltm("handover.schema")
    demos, out = tmp_path / "demos", tmp_path / "learned.schema"
    status = main(
        ["teach", "--synthetic", "--ltm", str(ltm), "--seed", "2", "--keep-demos", str(demos),
         "--out", str(out)]
    )  # fmt: skip
    assert status == 0
    printed = capsys.readouterr().out
    assert "both hands demonstrate in one session" in printed
    assert "left+right: handover of cup, 4 phases" in printed
    assert "left+right: carry of tray onto stand, 3 phases" in printed
    assert sorted(p.name for p in demos.iterdir()) == [
        "synthetic_both_2.events.jsonl", "synthetic_both_2.mvnx", "synthetic_both_2.scene.json"
    ]  # fmt: skip
    _, diagnostics = check(load_files([out]))
    assert diagnostics == []
    assert "pair, both(left,right), cup" in out.read_text(encoding="utf-8")
    assert out.with_suffix(".scene.toml").is_file()  # sas run finds the divided table
    # The kept recording taught again with --arm both gives the same learned subtasks.
    again = tmp_path / "again.schema"
    assert _teach_kept_recording(ltm, demos / "synthetic_both_2", "both", again) == 0
    strip = [line for line in again.read_text().splitlines() if not line.startswith("%")]
    assert strip == [line for line in out.read_text().splitlines() if not line.startswith("%")]
    capsys.readouterr()
    # One arm of the same recording: refused, since the task does not unfold for one arm.
    left = tmp_path / "left.schema"
    assert _teach_kept_recording(ltm, demos / "synthetic_both_2", "left", left) == 2
    err = capsys.readouterr().err
    assert "handover has two-arm leaves" in err and "--arm both" in err
    assert "Traceback" not in err and not left.exists()


def _teach_kept_recording(ltm: Path, recording: Path, arm: str, out: Path) -> int:
    """``sas teach`` of a kept recording (``recording`` + ``.mvnx``, ``.events.jsonl`` and
    ``.scene.json``) with ``--arm arm``: its exit status."""
    return main(
        ["teach", "--ltm", str(ltm), "--arm", arm,
         "--demo", f"{recording}.mvnx", "--events", f"{recording}.events.jsonl",
         "--scene", f"{recording}.scene.json", "--out", str(out)]
    )  # fmt: skip


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--synthetic", "--script", "take cup"], "demonstrated with both hands"),
        (["--synthetic", "--follow"], "drop --script and --follow"),
        (["--arm", "both"], "give --demo and --events with --arm both"),
        (["--synthetic", "--arms", "left"], "needs two arms"),
    ],
)
def test_bad_two_hand_teaching_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    out = tmp_path / "learned.schema"
    status = main(
        ["teach", "--ltm", str(shipped_ltm("handover.schema")), *extra, "--out", str(out)]
    )
    assert status == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not out.exists() and not sidecar_path(out).exists()
