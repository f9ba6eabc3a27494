"""Fuzzing the ``sas`` command: random commands, flag values and input files (random bytes, type
confusion in JSON and TOML, special files, paths through symbolic links). Whatever comes in:

* the exit status is 0, 1 or 2 (usage errors included);
* nothing escapes as a traceback, and none is printed;
* no input file was changed (a link stays a link, a FIFO a FIFO), and no temporary file is left.

Commands run in this process (``sas.cli.main.main``), each with a time limit, so that a read that
blocks (a FIFO opened for reading) fails the test instead of hanging it; a few cases also run
the real ``sas`` command as a subprocess.

The number of examples is ``SAS_FUZZ_EXAMPLES`` (default 150, about a minute on a shared 2-core
machine: the CI run); by hand, e.g. ``SAS_FUZZ_EXAMPLES=3000 pytest tests/cli/test_fuzz_cli.py``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from types import FrameType
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from sas.cli.main import main
from sas.language.parser import parse_text
from sas.resources import shipped_ltm

EXAMPLES = int(os.environ.get("SAS_FUZZ_EXAMPLES", "150"))
TIME_LIMIT_S = 60
PIZZA = shipped_ltm("pizza.schema").read_text(encoding="utf-8")
SCENE = shipped_ltm("pizza.scene.toml").read_text(encoding="utf-8")


def _good_trace() -> list[str]:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "t.jsonl"
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["run", str(shipped_ltm("pizza.schema")), "--trace", str(path)]) == 0
        return path.read_text(encoding="utf-8").splitlines()


TRACE = _good_trace()

# ------------------------------------------------------------------------------ strategies

#: Values that confuse a reader expecting another type, in JSON.
json_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=12),
    st.lists(st.integers(-3, 3), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)
#: TOML spellings of values of every type, the non-numbers included.
toml_values = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "+nan", "1e999", "-1", "0", "true", '"x"', "[]"]),
    st.sampled_from(["{}", "[1, 2]", "[nan, 0]", '["left"]', "99999999999999999999999"]),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.integers(-(2**40), 2**40).map(str),
)
#: Flag values: numbers of every size, non-numbers, words.
flag_values = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e999", "0", "-0", "-1", "abc", "", "1e-300"]),
    st.integers(-(2**64), 2**64).map(str),
    st.floats().map(repr),
)


@st.composite
def mutated_text(draw: st.DrawFn, text: str) -> bytes:
    """``text`` with a few random byte-level edits, or random bytes altogether."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.binary(max_size=300))
    data = bytearray(text.encode("utf-8"))
    for _ in range(draw(st.integers(0, 4))):
        at = draw(st.integers(0, len(data)))
        edit = draw(st.integers(0, 2))
        if edit == 0:
            data[at:at] = draw(st.binary(min_size=1, max_size=8))
        elif edit == 1:
            del data[at : at + draw(st.integers(1, 40))]
        else:
            data[at:at] = draw(st.sampled_from([b"\x1b]0;t\x07", b"\xff", b"\x00", b"%", b"."]))
    return bytes(data)


@st.composite
def scene_bytes(draw: st.DrawFn) -> bytes:
    """The pizza scene with one value retyped, a key added or removed, or byte noise."""
    lines = SCENE.splitlines()
    kind = draw(st.integers(0, 3))
    if kind == 3:
        return draw(mutated_text(SCENE))
    assignments = [i for i, line in enumerate(lines) if "=" in line and not line.startswith("#")]
    at = draw(st.sampled_from(assignments))
    key = lines[at].split("=")[0].strip()
    if kind == 0:
        lines[at] = f"{key} = {draw(toml_values)}"
    elif kind == 1:
        lines.insert(at, f"{draw(st.sampled_from(['spede_m_s', 'reach', 'x']))} = 1")
    else:
        del lines[at]
    return ("\n".join(lines) + "\n").encode("utf-8")


@st.composite
def trace_bytes(draw: st.DrawFn) -> bytes:
    """The pizza trace with one field of one line retyped or removed, cut short, or noise."""
    lines = [json.loads(line) for line in TRACE]
    kind = draw(st.integers(0, 3))
    if kind == 3:
        return draw(mutated_text("\n".join(TRACE[:3]) + "\n"))
    at = draw(st.integers(0, len(lines) - 1))
    if kind == 2:
        lines = lines[: at + 1]
    else:
        key = draw(st.sampled_from(sorted(lines[at])))
        if kind == 0:
            lines[at][key] = draw(json_values)
        else:
            del lines[at][key]
    return "".join(json.dumps(line) + "\n" for line in lines).encode("utf-8")


#: How an input path is made: the file itself, through links, or no file at all.
PATH_KINDS = ("file", "file", "file", "link", "dangling", "loop", "fifo", "folder", "null")


def place(folder: Path, name: str, data: bytes, kind: str) -> Path:
    """Put ``data`` at ``folder/name`` as ``kind`` says; return the path a command is given."""
    path = folder / name
    if kind == "file":
        path.write_bytes(data)
    elif kind == "link":
        (folder / "real").mkdir(exist_ok=True)
        (folder / "real" / name).write_bytes(data)
        path.symlink_to(Path("real") / name)
    elif kind == "dangling":
        path.symlink_to(f"absent-{name}")
    elif kind == "loop":
        path.symlink_to(name)
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    else:
        path.symlink_to(os.devnull)
    return path


@st.composite
def invocations(draw: st.DrawFn, folder: Path) -> list[str]:
    """A command line over input files placed in ``folder``."""
    good = st.booleans()  # about half the inputs are sound, so that commands get far
    schema_data = PIZZA.encode() if draw(good) else draw(mutated_text(PIZZA))
    schema_kind = "file" if draw(good) else draw(st.sampled_from(PATH_KINDS))
    schema = str(place(folder, "t.schema", schema_data, schema_kind))
    command = draw(st.sampled_from(["check", "fmt", "show", "run", "replay", "timeline", "wm"]))
    flag = lambda: draw(flag_values)  # noqa: E731
    if command == "check":
        return ["check", schema]
    if command == "fmt":
        other = place(folder, "u.schema", draw(mutated_text(PIZZA)), "file")
        return ["fmt", *(["--check"] if draw(st.booleans()) else []), schema, str(other)]
    if command == "show":
        return ["show", schema, draw(st.sampled_from(["pizza", "add(A,oil)", "x(", flag()]))]
    if command == "run":
        scene_data = SCENE.encode() if draw(good) else draw(scene_bytes())
        scene_kind = "file" if draw(good) else draw(st.sampled_from(PATH_KINDS))
        scene = place(folder, "s.toml", scene_data, scene_kind)
        argv = ["run", schema, "--scene", str(scene), "--quiet"]
        argv += [f"--seed={draw(st.sampled_from(['0', '3', '17', flag()]))}"]
        argv += [f"--max-cycles={draw(st.sampled_from(['50', '3', flag()]))}"]
        if draw(st.booleans()):
            out = place(folder, "out.jsonl", b"old\n", draw(st.sampled_from(PATH_KINDS)))
            argv += ["--trace", str(out)]
        return argv
    trace_data = "".join(f"{line}\n" for line in TRACE).encode() if draw(good) else None
    trace_kind = "file" if draw(good) else draw(st.sampled_from(PATH_KINDS))
    trace = str(place(folder, "t.jsonl", trace_data or draw(trace_bytes()), trace_kind))
    if command == "replay":
        return ["replay", trace, f"--cycle={draw(st.sampled_from(['0', '3', flag()]))}"]
    if command == "timeline":
        argv = ["timeline", trace, "--out", str(folder / "g.svg")]
        return [
            *argv,
            f"--width={draw(st.sampled_from(['12', flag()]))}",
            f"--dpi={draw(st.sampled_from(['50', flag()]))}",
        ]
    at = f"--at={draw(st.sampled_from(['2', flag()]))}"
    return ["wm", schema, "--trace", trace, at, "--out", str(folder / "w.dot")]


# ------------------------------------------------------------------------------ the property


class Hung(BaseException):
    """A command ran past its time limit (a read that blocks, or a loop)."""


def _hung(signum: int, frame: FrameType | None) -> None:
    raise Hung


@contextlib.contextmanager
def time_limit(seconds: int) -> Iterator[None]:
    previous = signal.signal(signal.SIGALRM, _hung)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def snapshot(folder: Path) -> dict[str, Any]:
    """Every entry under ``folder``: a link's target, a FIFO, a folder, or a file's bytes."""
    entries: dict[str, Any] = {}
    for path in sorted(folder.rglob("*")):
        name = str(path.relative_to(folder))
        if path.is_symlink():
            entries[name] = ("link", os.readlink(path))
        elif path.is_fifo():
            entries[name] = ("fifo",)
        elif path.is_dir():
            entries[name] = ("folder",)
        else:
            entries[name] = ("file", path.read_bytes())
    return entries


def run_sas(argv: list[str]) -> tuple[int, str]:
    """Exit status and everything printed by ``sas ARGV``, run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            with time_limit(TIME_LIMIT_S):
                status = main(argv)
        except SystemExit as usage:
            status = usage.code if isinstance(usage.code, int) else 2
        except Hung:
            pytest.fail(f"sas {' '.join(argv)} ran over {TIME_LIMIT_S} s")
    return status, out.getvalue() + err.getvalue()


#: Files a command is asked to write (outputs), and the inputs ``sas fmt`` may rewrite.
OUTPUTS = {"g.svg", "w.dot"}


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(st.data())
def test_the_cli_never_crashes_and_never_changes_its_inputs(data: st.DataObject) -> None:
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        argv = data.draw(invocations(folder))
        before = snapshot(folder)
        status, printed = run_sas(argv)
        after = snapshot(folder)
    event(f"{argv[0]} exit {status}")
    assert status in (0, 1, 2), (argv, status, printed[-2000:])
    assert "Traceback" not in printed, (argv, printed[-2000:])
    assert not [n for n in after if Path(n).name.startswith(".")], (argv, after.keys())
    rewritable = set()
    if argv[0] == "fmt" and "--check" not in argv:
        rewritable = {"t.schema", "real/t.schema", "u.schema"}
    for entry, was in before.items():
        now = after.get(entry)
        if entry in rewritable and was[0] == "file" and now is not None and now[0] == "file":
            if now != was:  # formatted in place: the same statements, in canonical form
                old, new = (parse_text(e[1].decode("utf-8")).statements for e in (was, now))
                assert old == new, (argv, entry)
            continue
        if argv[0] == "run" and "--trace" in argv and entry in ("out.jsonl", "real/out.jsonl"):
            assert now is not None and now[0] == was[0], (argv, was, now)  # a link stays one
            continue
        assert now == was, (argv, entry, was[:1], None if now is None else now[:1])
    new = set(after) - set(before) - OUTPUTS - {"absent-out.jsonl"}
    assert not new, (argv, new)


# ------------------------------------------------------------------------ as a real process


def sas_process(argv: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    return subprocess.run(
        [sys.executable, "-m", "sas.cli.main", *argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["check", "loop.schema"], "symbolic links|Symlink loop"),
        (["run", "PIZZA", "--scene", "nan.toml"], "speed_m_s: must be a finite number"),
        (["run", "PIZZA", "--trace", "fifo"], "it is a FIFO, not a regular file"),
        (["timeline", "fifo", "--out", "g.png", "--dpi", "inf"], "--dpi: must be a finite"),
        (["replay", "latin.jsonl", "--cycle", "0"], "latin.jsonl:1: not valid UTF-8"),
    ],
)
def test_the_real_command_exits_2_with_one_message(
    tmp_path: Path, argv: list[str], message: str
) -> None:
    import re

    (tmp_path / "loop.schema").symlink_to("loop.schema")
    (tmp_path / "nan.toml").write_text(SCENE.replace("speed_m_s = 0.25", "speed_m_s = nan"))
    (tmp_path / "latin.jsonl").write_bytes(b'{"type": "header", "x": "\xe9"}\n')
    os.mkfifo(tmp_path / "fifo")
    argv = [str(shipped_ltm("pizza.schema")) if a == "PIZZA" else a for a in argv]
    result = sas_process(argv, tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    assert re.search(message, result.stderr), result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["loop.schema", "nan.toml", "latin.jsonl", "fifo"]
    )
