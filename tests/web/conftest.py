"""Fixtures of the browser view's tests: a real headless Chromium, servers on free ports.

The browser is Debian's Chromium (``/usr/bin/chromium``) driven by Playwright, with a fresh
profile and no network of its own. Where it (or Playwright, or aiohttp) is missing the tests
skip with the reason, except under CI (``CI`` set), where a missing browser fails them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from sas.web.chromium import CHROMIUM_PATH, HEADLESS_ARGS

ROOT = Path(__file__).resolve().parents[2]
PIZZA = ROOT / "ltm" / "pizza.schema"
#: Seconds a page is given to show what a test waits for.
PAGE_TIMEOUT_MS = 20_000


def missing(reason: str) -> None:
    """Skip for ``reason``, or fail under CI, which must run every browser test."""
    if os.environ.get("CI"):
        pytest.fail(f"CI must run the browser tests: {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def browser() -> Iterator[Any]:
    """A headless Chromium context (fresh profile), shared by the tests of a session."""
    try:
        import aiohttp  # noqa: F401
        from playwright.sync_api import sync_playwright
    except ImportError as error:
        missing(f"the browser tests need {error.name} (pip install -e '.[test]')")
    if not (Path(CHROMIUM_PATH).is_file() or shutil.which(CHROMIUM_PATH)):
        missing(f"no Chromium at {CHROMIUM_PATH} (apt-get install chromium)")
    profile = tempfile.mkdtemp(prefix="sas-chromium-")
    with sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM_PATH, headless=True, args=list(HEADLESS_ARGS)
        )
        context.set_default_timeout(PAGE_TIMEOUT_MS)
        try:
            yield context
        finally:
            context.close()
            shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    page = browser.new_page()
    try:
        yield page
    finally:
        if not page.is_closed():
            page.close()


@pytest.fixture(scope="session")
def pizza_trace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A trace of the shipped pizza in the symbolic world, seed 2 (contention at cycle 2)."""
    path = tmp_path_factory.mktemp("trace") / "pizza.jsonl"
    sas(["run", str(PIZZA), "--seed", "2", "--quiet", "--trace", str(path)], check=True)
    return path


def sas(arguments: list[str], check: bool = False) -> subprocess.CompletedProcess[str]:
    """Run the ``sas`` command of this tree to completion (60 s at most)."""
    completed = subprocess.run(
        [sys.executable, "-m", "sas.cli.main", *arguments],
        capture_output=True,
        text=True,
        timeout=60,
        env=environment(),
    )
    if check and completed.returncode != 0:
        raise AssertionError(completed.stderr)
    return completed


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.setdefault("MUJOCO_GL", "egl")
    env["PYTHONUNBUFFERED"] = "1"
    return env
