"""The README and the docs: the first lines, pictures and links exist, the CLI reference is
generated from the parsers."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import imageio.v3 as iio
import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
DOCS = [*sorted((ROOT / "docs").glob("*.md")), ROOT / "examples" / "README.md"]


def test_readme_starts_with_the_two_commands() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert lines[:6] == [
        "# sas",
        "",
        "```bash",
        "pip install -e . && sas demo",
        "pip install -e '.[test]' && pytest",
        "```",
    ]


def test_readme_pictures_are_real_pngs() -> None:
    pictures = re.findall(r"!\[[^\]]+\]\(([^)]+)\)", README.read_text(encoding="utf-8"))
    assert len(pictures) >= 4
    for picture in pictures:
        image = iio.imread(ROOT / picture)
        assert image.ndim == 3 and min(image.shape[:2]) >= 200, picture
        assert image[:, :, :3].std() > 10, f"{picture} is blank"


@pytest.mark.parametrize("page", [README, *DOCS], ids=lambda p: p.name)
def test_relative_links_exist(page: Path) -> None:
    for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+://", target):
            continue
        assert (page.parent / target).exists(), f"{page.name} links to missing {target}"


def test_cli_reference_is_up_to_date() -> None:
    spec = importlib.util.spec_from_file_location("make_cli", ROOT / "docs/make_cli_reference.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    expected = module.cli_reference()
    actual = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert actual == expected, "docs/cli.md is out of date: run python docs/make_cli_reference.py"
    from sas.cli.main import COMMAND_MODULES

    for name in COMMAND_MODULES:
        assert f"## sas {name}\n" in actual


def test_readme_symbolic_commands_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's first look, up to the teaching (the tutorial's test covers teaching)."""
    import io
    import shlex

    from sas.cli.main import main

    block = re.search(r"## A first look\n\n```bash\n(.*?)```", README.read_text(), re.S)
    assert block is not None
    lines = [line.split("#")[0].strip() for line in block.group(1).splitlines()]
    symbolic = [line for line in lines if line.startswith("sas ") and "learned" not in line]
    assert len(symbolic) == 6
    (tmp_path / "ltm").symlink_to(ROOT / "ltm")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("sys.stdin", io.StringIO("n\nb\nq\n"))
    for line in symbolic:
        assert main(shlex.split(line)[1:]) == 0, line
    assert (tmp_path / "wm.png").is_file() and (tmp_path / "gantt.png").is_file()


def test_teaching_lists_every_predicate_with_its_roles_and_parameters() -> None:
    from sas.predicates.library import PREDICATES

    text = (ROOT / "docs" / "teaching.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `(\w+)` \| ([\w, ]*) \|\s*(.*?)\s*\| .*\|$", text, re.M)
    assert rows
    assert [name for name, _, _ in rows] == list(PREDICATES)
    for name, roles, parameters in rows:
        predicate = PREDICATES[name]
        assert roles.split(", ") == list(predicate.role_names), name
        assert re.findall(r"`(\w+)` \(", parameters) == [p.name for p in predicate.parameters]
        for p in predicate.parameters:
            if p.default is not None:
                given = re.search(rf"`{p.name}` \(([-\d.]+)\)", parameters)
                assert given and float(given.group(1)) == p.default, (name, p.name)
