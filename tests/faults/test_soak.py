"""A short version of benchmarks/soak_executive.py: many cycles under random event streams with
memory bounded after warm-up (slow: run with ``pytest -m slow``)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

SOAK = Path(__file__).resolve().parents[2] / "benchmarks" / "soak_executive.py"


def load_soak() -> ModuleType:
    spec = importlib.util.spec_from_file_location("soak_executive", SOAK)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_a_hundred_thousand_cycles_never_hang_and_keep_memory_bounded() -> None:
    figures = load_soak().soak(100_000, seed=1, warm_up=20_000)
    assert figures.cycles == 100_000
    assert figures.verdicts["hung"] == 0 and figures.verdicts["crashed"] == 0, figures.bad_runs
    assert figures.verdicts["done"] > 0 and figures.verdicts["failed"] > 0  # faults bit
    assert figures.trace_bytes > 1_000_000  # every cycle went to disk
    assert figures.peak_growth_kib < 256, figures.growth_by_run
