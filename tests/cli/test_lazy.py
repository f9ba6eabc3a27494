"""LazyChoices and LazyParser defer their module until argparse needs it."""

from __future__ import annotations

import argparse

import pytest

from sas.cli.lazy import LazyChoices, LazyParser


def test_lazy_choices_reads_its_function_only_when_asked() -> None:
    choices = LazyChoices("sas.world.factory:world_names")
    from sas.world.factory import world_names

    assert list(choices) == list(world_names())
    assert "symbolic" in choices
    assert "no-such-world" not in choices
    assert len(choices) == len(world_names())


def test_lazy_choices_reject_an_unknown_value_through_argparse() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument(
        "--world", choices=LazyChoices("sas.world.factory:world_names"), metavar="W"
    )
    assert parser.parse_args(["--world", "symbolic"]).world == "symbolic"
    with pytest.raises(SystemExit):
        parser.parse_args(["--world", "no-such-world"])


def test_lazy_parser_configures_itself_once_on_first_parse() -> None:
    calls: list[str] = []

    def configure(parser: argparse.ArgumentParser) -> None:
        calls.append("configured")
        parser.add_argument("--trials", type=int, default=3)

    root = argparse.ArgumentParser()
    commands = root.add_subparsers(dest="command", parser_class=LazyParser)
    commands.add_parser("pizza", configure=configure)
    assert calls == []
    assert root.parse_args(["pizza", "--trials", "5"]).trials == 5
    assert root.parse_args(["pizza"]).trials == 3
    assert calls == ["configured"]
