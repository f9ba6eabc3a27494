"""The teacher's events file: reading, writing, and clear errors naming the file and line."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sas.errors import InputError
from sas.teaching.events import Command, CommandKind, read_events, write_events

HEADER = '{"format": "sas-teaching-events", "version": 1}\n'


def _file(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "demo.events.jsonl"
    path.write_text(HEADER + body, encoding="utf-8")
    return path


def test_reads_commands_in_order(tmp_path: Path) -> None:
    path = _file(
        tmp_path,
        "# the teacher names the first topping\n"
        '{"time_s": 0, "kind": "cue", "object": "tomato"}\n\n'
        '{"time_s": 2.5, "kind": "close", "arm": "left"}\n'
        '{"time_s": 7.0, "kind": "point", "object": "pizza", "arm": "left"}\n'
        '{"time_s": 9.0, "kind": "open", "arm": "left"}\n',
    )
    commands = read_events(path)
    assert [c.kind for c in commands] == [
        CommandKind.CUE, CommandKind.CLOSE, CommandKind.POINT, CommandKind.OPEN,
    ]  # fmt: skip
    assert commands[0].object == "tomato" and commands[0].arm is None
    assert commands[0].concerns("right") and not commands[1].concerns("right")
    assert commands[1].time_s == 2.5


def test_write_then_read_gives_the_same_commands(tmp_path: Path) -> None:
    commands = (
        Command(0.0, CommandKind.CUE, None, "oil", None),
        Command(1.25, CommandKind.CLOSE, "right"),
        Command(3.0, CommandKind.CUE, "right", None, "pour"),
        Command(4.5, CommandKind.OPEN, "right"),
    )
    path = tmp_path / "out.jsonl"
    write_events(path, commands)
    assert read_events(path) == commands


@pytest.mark.parametrize(
    ("line", "message"),
    [
        (
            '{"time_s": 1, "kind": "close", "arm": "middle"}',
            "unknown arm 'middle' (arms: left, right)",
        ),
        ('{"time_s": 1, "kind": "close"}', "a close command needs an arm"),
        ('{"time_s": 1, "kind": "wave", "arm": "left"}', "unknown kind 'wave'"),
        ('{"time_s": NaN, "kind": "open", "arm": "left"}', "finite number"),
        ('{"time_s": -1, "kind": "open", "arm": "left"}', "before the demonstration starts"),
        ('{"time_s": 1, "kind": "cue"}', "a cue names an object or a task"),
        ('{"time_s": 1, "kind": "point"}', "pointing needs the object"),
        ('{"time_s": 1, "kind": "open", "arm": "left", "force": 3}', "unknown field(s) force"),
        ('{"time_s": 1, "kind": "open", "arm": "left"', "not JSON"),
    ],
)
def test_bad_line_names_file_and_line(tmp_path: Path, line: str, message: str) -> None:
    path = _file(tmp_path, '{"time_s": 0.5, "kind": "cue", "object": "oil"}\n' + line + "\n")
    with pytest.raises(InputError) as error:
        read_events(path)
    assert f"{path}:3:" in str(error.value)
    assert message in str(error.value)


def test_commands_out_of_time_order_are_refused(tmp_path: Path) -> None:
    path = _file(
        tmp_path,
        '{"time_s": 2, "kind": "close", "arm": "left"}\n'
        '{"time_s": 1, "kind": "open", "arm": "left"}\n',
    )
    with pytest.raises(InputError, match=r":3: time 1.0 s is before the previous"):
        read_events(path)


def test_header_is_required(tmp_path: Path) -> None:
    path = tmp_path / "bare.jsonl"
    path.write_text('{"time_s": 1, "kind": "open", "arm": "left"}\n', encoding="utf-8")
    with pytest.raises(InputError, match="not a sas events file"):
        read_events(path)


names = st.text(alphabet="abcdefghij_", min_size=1, max_size=8)
command = st.builds(
    Command,
    time_s=st.floats(0, 1e4, allow_nan=False),
    kind=st.sampled_from(list(CommandKind)),
    arm=st.sampled_from(["left", "right"]),
    object=names,
    task=st.none() | names,
)


@settings(max_examples=100, deadline=None)
@given(commands=st.lists(command, max_size=12))
def test_any_command_list_round_trips(
    tmp_path_factory: pytest.TempPathFactory, commands: list[Command]
) -> None:
    ordered = tuple(sorted(commands, key=lambda c: c.time_s))
    ordered = tuple(Command(round(c.time_s, 6), c.kind, c.arm, c.object, c.task) for c in ordered)
    path = tmp_path_factory.mktemp("events") / "e.jsonl"
    write_events(path, ordered)
    assert read_events(path) == ordered


def test_cues_naming_unknown_objects_or_tasks_are_input_errors() -> None:
    from sas.teaching.events import check_cue_names

    objects, names = ("tomato", "pizza"), ("pour", "take", "add")
    good = (
        Command(0.0, CommandKind.CUE, None, "tomato"),
        Command(1.0, CommandKind.CUE, task="pour"),
    )
    check_cue_names(good, objects, names, "e.jsonl")
    with pytest.raises(InputError, match=r"the cue at 2.00 s names 'tomatoe', which is no obj"):
        check_cue_names([Command(2.0, CommandKind.CUE, None, "tomatoe")], objects, names, "e")
    with pytest.raises(InputError, match=r"the point at 3.00 s names 'oil'"):
        check_cue_names([Command(3.0, CommandKind.POINT, None, "oil")], objects, names, "e")
    with pytest.raises(InputError, match=r"names the task 'bake', which no schema"):
        check_cue_names([Command(4.0, CommandKind.CUE, task="bake")], objects, names, "e")
