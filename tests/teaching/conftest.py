"""Shared, expensive fixtures: the synthetic teacher's two one-arm pizza sessions, taught once."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from sas.language.parser import parse_task
from sas.ltm import LTM, load_ltm
from sas.resources import shipped_ltm
from sas.teaching.events import read_events
from sas.teaching.mvnx import read_mvnx
from sas.teaching.pipeline import SessionOutcome, teach_arm
from sas.teaching.synthetic import SyntheticSession, teach_synthetic


@dataclass(frozen=True)
class TaughtPizza:
    base: LTM
    demos: dict[str, SyntheticSession]
    outcomes: dict[str, SessionOutcome]
    folder: Path


@pytest.fixture(scope="session")
def taught_pizza(tmp_path_factory: pytest.TempPathFactory) -> TaughtPizza:
    folder = tmp_path_factory.mktemp("pizza_teaching")
    base = load_ltm(shipped_ltm("pizza.schema"))
    demos = {}
    outcomes = {}
    for arm, seed in (("left", 11), ("right", 12)):
        demo = teach_synthetic(arm, folder, seed=seed)
        demos[arm] = demo
        outcomes[arm] = teach_arm(
            base,
            parse_task("pizza"),
            arm,
            read_mvnx(demo.mvnx_path),
            read_events(demo.events_path),
            demo.scene,
        )
    return TaughtPizza(base, demos, outcomes, folder)
