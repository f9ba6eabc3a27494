"""``sas fmt``: canonical rewrite in place, idempotent, comments kept; ``--check`` only reports."""

from __future__ import annotations

from pathlib import Path

import pytest

from sas.cli.main import main

MESSY = "% pizza\narms  left ,right .   % both\n\n\nschema( t , <(a , x.y&z.w)> , true ).\n"
CANONICAL = "% pizza\narms left, right.  % both\n\nschema(t, <\n    (a, x.y & z.w)\n>, true).\n"


def test_fmt_rewrites_in_canonical_form(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "m.schema"
    path.write_text(MESSY, encoding="utf-8")
    assert main(["fmt", str(path)]) == 0
    assert path.read_text(encoding="utf-8") == CANONICAL
    assert main(["fmt", str(path)]) == 0
    assert path.read_text(encoding="utf-8") == CANONICAL
    assert [p.name for p in tmp_path.iterdir()] == ["m.schema"]


def test_fmt_check_reports_without_writing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "m.schema"
    path.write_text(MESSY, encoding="utf-8")
    assert main(["fmt", "--check", str(path)]) == 1
    assert "not in canonical form" in capsys.readouterr().out
    assert path.read_text(encoding="utf-8") == MESSY
    path.write_text(CANONICAL, encoding="utf-8")
    assert main(["fmt", "--check", str(path)]) == 0


def test_fmt_leaves_a_broken_file_alone(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "b.schema"
    path.write_text("schema(t, <>, true)", encoding="utf-8")
    assert main(["fmt", str(path)]) == 1
    assert f"{path}:1:20: error:" in capsys.readouterr().out
    assert path.read_text(encoding="utf-8") == "schema(t, <>, true)"


def test_comments_before_a_final_dot_move_to_the_line_before_their_statement(
    tmp_path: Path,
) -> None:
    """docs/language.md: a comment inside a statement moves to the line before it. A comment
    between a statement's last token and its '.' is inside it (it trailed it, or followed it,
    before)."""
    path = tmp_path / "dots.schema"
    path.write_text(
        "arms left % arms\n.\nobjects a % objects\n  .\n"
        "schema(t, <>, a.ok) % paren\n.\nschema(u, <>, a.ok)\n% own line\n. % after the dot\n"
    )
    assert main(["fmt", str(path)]) == 0
    assert path.read_text() == (
        "% arms\narms left.\n% objects\nobjects a.\n% paren\nschema(t, <>, a.ok).\n"
        "% own line\nschema(u, <>, a.ok).  % after the dot\n"
    )
    assert main(["fmt", "--check", str(path)]) == 0
