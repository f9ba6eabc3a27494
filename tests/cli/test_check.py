"""``sas check``: diagnostics of every file, exit 0 clean / 1 errors / 2 usage."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main
from sas.resources import shipped_ltm


def write(folder: Path, name: str, text: str) -> str:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_clean_shipped_file_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(shipped_ltm("pizza.schema"))]) == 0
    assert "0 error(s), 0 warning(s)" in capsys.readouterr().out


def test_errors_of_all_files_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = write(tmp_path, "bad.schema", "schema(a, <(b, true)>, true).\n")
    broken = write(tmp_path, "broken.schema", "schema(a, <>, true)\n")
    assert main(["check", bad, broken]) == 1
    out = capsys.readouterr().out
    assert f"{bad}:1:13: error: unknown subtask b" in out
    assert f"{broken}:1:20: error: unexpected end of file; expected '.'" in out
    assert "2 file(s) checked: 2 error(s), 0 warning(s)" in out
    assert "Traceback" not in out


def test_warnings_alone_exit_0(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "w.schema", "schema(a, <(b, true)>, x.y).\nschema(b, <>, true).\n")
    assert main(["check", path]) == 0
    assert f"{path}:1:24: warning: postcondition x.y" in capsys.readouterr().out


def test_missing_file_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(tmp_path / "none.schema")]) == 2
    err = capsys.readouterr().err
    assert "cannot read" in err and "Traceback" not in err


def test_no_file_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as caught:
        main(["check"])
    assert caught.value.code == 2


def test_a_releaser_typo_is_a_located_warning_and_exits_0(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(
        tmp_path,
        "cup.schema",
        "arms left, right.\nobjects cup.\n"
        "schema(serve, <\n"
        "    (subtask(A,take,cup), A.hand.free),\n"
        "    (subtask(A,pour,cup), A.cup.takn)\n"
        ">, cup.used).\n"
        "schema(subtask(A,take,O), <>, A.O.taken).\n"
        "schema(subtask(A,pour,O), <>, O.used).\n",
    )
    assert main(["check", path]) == 0
    out = capsys.readouterr().out
    assert (
        f"{path}:5:27: warning: nothing makes 'A.cup.takn' true: no postcondition in the LTM "
        "mentions it and the scene does not declare it (declared: {A}.hand.free, {A}.{O}.taken; "
        "a typo?)"
    ) in out
    assert "1 file(s) checked: 0 error(s), 1 warning(s)" in out
