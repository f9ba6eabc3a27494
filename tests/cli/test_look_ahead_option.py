"""``--look-ahead / --no-look-ahead`` reaches the executive of ``sas run``, ``sas experiment``
and ``sas demo``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sas.cli.main import build_parser, main
from sas.resources import shipped_ltm


@pytest.mark.parametrize(("flag", "expected"), [([], True), (["--no-look-ahead"], False)])
def test_sas_run_writes_the_mode_into_its_trace(
    tmp_path: Path, flag: list[str], expected: bool
) -> None:
    trace = tmp_path / "run.jsonl"
    schema = str(shipped_ltm("pizza.schema"))
    assert main(["run", schema, "--quiet", "--trace", str(trace), *flag]) == 0
    header = json.loads(trace.read_text().splitlines()[0])
    assert header["config"]["look_ahead"] is expected


@pytest.mark.parametrize(
    "command", [["experiment", "pizza"], ["demo"], ["run", "x.schema"]], ids=lambda c: c[0]
)
def test_every_command_takes_both_forms(command: list[str]) -> None:
    parser = build_parser()
    assert parser.parse_args([*command]).look_ahead is True
    assert parser.parse_args([*command, "--no-look-ahead"]).look_ahead is False
    assert parser.parse_args([*command, "--look-ahead"]).look_ahead is True
