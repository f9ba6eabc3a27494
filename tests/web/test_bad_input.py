"""Bad input to the browser view: a clear message on the page and in the terminal, never a
traceback; nothing outside the page's folder is served."""

from __future__ import annotations

import argparse
import http.client
import logging
import socket
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from sas.cli.serve import ServedRun
from sas.errors import InputError
from sas.web.server import STATIC, WebServer, static_file
from sas.web.session import trace_session
from tests.web.conftest import PIZZA, sas
from tests.web.runs import interrupted, sas_process, slow_pizza


@pytest.fixture
def busy_port() -> Iterator[int]:
    """A port on 127.0.0.1 that something else listens on."""
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        yield taken.getsockname()[1]


def test_a_file_that_is_not_a_trace_is_refused(tmp_path: Path) -> None:
    text = tmp_path / "notes.txt"
    text.write_text("this is not a trace\n")
    run = sas(["serve", str(text), "--port", "0"])
    assert run.returncode == 2
    assert "not a JSON line" in run.stderr and "Traceback" not in run.stderr
    header_only = tmp_path / "other.jsonl"
    header_only.write_text('{"type": "cycle", "cycle": 0}\n')
    run = sas(["serve", str(header_only), "--port", "0"])
    assert run.returncode == 2
    assert "starts with a header" in run.stderr and "Traceback" not in run.stderr


def test_a_trace_cut_mid_way_shows_the_cycles_before_and_says_why(
    page: Any, pizza_trace: Path, tmp_path: Path
) -> None:
    lines = pizza_trace.read_text().splitlines()
    cut = tmp_path / "cut.jsonl"
    cut.write_text("\n".join(lines[:6]) + "\n" + lines[6][: len(lines[6]) // 2] + "\n")
    with sas_process(["serve", str(cut), "--port", "0"]) as (process, url):
        page.goto(url)
        page.wait_for_selector("#error:not([hidden])")
        assert "cut.jsonl:7: not a JSON line" in page.text_content("#error")
        assert "showing the 5 cycles before it" in page.text_content("#error")
        page.wait_for_selector('#wm .node[data-id="1"]')
        status, _, err = interrupted(process)
    assert status == 0
    assert "cut.jsonl:7: not a JSON line" in err and "Traceback" not in err


def test_a_port_in_use_is_a_clear_error(busy_port: int, pizza_trace: Path) -> None:
    for arguments in (
        ["serve", str(pizza_trace)],
        ["run", str(PIZZA), "--quiet", "--serve"],
    ):
        run = sas([*arguments, "--port", str(busy_port)])
        assert run.returncode == 2, run.stderr
        assert f"port {busy_port} on 127.0.0.1 is in use" in run.stderr
        assert "Traceback" not in run.stderr


def test_a_port_out_of_range_is_a_usage_error(pizza_trace: Path) -> None:
    run = sas(["serve", str(pizza_trace), "--port", "70000"])
    assert run.returncode == 2
    assert "must be between 0 and 65535, not 70000" in run.stderr


def test_another_host_must_be_asked_for_and_gets_a_warning(pizza_trace: Path) -> None:
    logs: list[str] = []
    with WebServer(trace_session(pizza_trace), port=0, log=logs.append) as server:
        assert server.url.startswith("http://127.0.0.1:")
    assert not any("warning" in line for line in logs)
    with WebServer(trace_session(pizza_trace), "0.0.0.0", port=0, log=logs.append):
        pass
    assert any("warning: serving on 0.0.0.0" in line for line in logs)


def test_a_closed_tab_is_one_line_in_the_log_and_the_run_goes_on(
    browser: Any, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.DEBUG)
    logs: list[str] = []
    session, run = slow_pizza(pause_s=0.1)
    with WebServer(session, port=0, log=logs.append) as server:
        first = browser.new_page()
        first.goto(server.url)
        first.wait_for_selector('#status[data-state="running"]')
        run.start()
        first.wait_for_function("() => /cycle [2-9]/.test(document.body.textContent)")
        first.close()  # while updates are flowing
        second = browser.new_page()
        try:
            second.goto(server.url)
            second.wait_for_selector('#status[data-state="done"]')
        finally:
            second.close()
        run.join(timeout=30)
    assert logs[:2] == ["a page opened (1 watching)", "a page closed (0 watching)"]
    assert not any(record.exc_info for record in caplog.records), caplog.text
    assert "Traceback" not in caplog.text


def test_a_run_that_fails_says_so_on_the_page_and_in_the_terminal(page: Any) -> None:
    fault = "arm_disabled(left, 2)"
    arguments = ["run", str(PIZZA), "--arms", "left", "--fault", fault, "--quiet"]
    with sas_process([*arguments, "--serve", "--port", "0"]) as (process, url):
        page.goto(url)
        page.wait_for_selector("#error:not([hidden])")
        shown = page.text_content("#error")
        assert "the run ended failed" in shown and "left arm disabled at 2.00 s" in shown
        status, out, err = interrupted(process)
    assert status == 1
    assert "left arm disabled at 2.00 s" in out and "Traceback" not in err + out


def test_a_run_that_raises_shows_the_error_on_the_page(page: Any) -> None:
    args = argparse.Namespace(file="pizza.schema", host="127.0.0.1", port=0, serve=True)
    session, _ = slow_pizza()
    served = ServedRun(args, _NoExecutive(), object(), dict(session.header))
    failed: list[BaseException] = []

    def broken_run() -> None:
        try:
            with served:
                raise InputError("the world broke at cycle 3")
        except InputError as error:
            failed.append(error)

    thread = threading.Thread(target=broken_run, daemon=True)
    thread.start()
    try:
        _wait_until(lambda: served.session is not None and served.session.status.state == "error")
        page.goto(served.server.url)
        page.wait_for_selector("#error:not([hidden])")
        assert "the run failed: the world broke at cycle 3" in page.text_content("#error")
    finally:
        if served.server is not None:
            served.server.stop()
        thread.join(timeout=20)
    assert failed and "the world broke" in str(failed[0])


class _NoExecutive:
    """An executive that never ran a cycle (the page's feed reads nothing of it before)."""


def _wait_until(condition: Any, timeout_s: float = 20.0) -> None:
    import time

    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("timed out")
        time.sleep(0.05)


@pytest.mark.parametrize(
    "path",
    [
        "/static/../server.py",
        "/static/..%2fserver.py",
        "/static/%2e%2e/%2e%2e/errors.py",
        "/static/..%5cserver.py",
        "/static//etc/passwd",
        "/static/%2fetc%2fpasswd",
    ],
)
def test_files_outside_the_static_folder_are_refused(pizza_trace: Path, path: str) -> None:
    with WebServer(trace_session(pizza_trace), port=0, log=lambda _: None) as server:
        connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
        connection.request("GET", path)  # sent as it is: http.client does not normalise
        response = connection.getresponse()
        body = response.read()
        connection.request("GET", "/static/app.js")
        served = connection.getresponse()
        served_body = served.read()
    assert response.status in (400, 403, 404)
    assert b"import" not in body and b"root:" not in body
    assert served.status == 200 and served_body == (STATIC / "app.js").read_bytes()


def test_static_file_resolves_only_inside_the_folder() -> None:
    assert static_file("app.js") == (STATIC / "app.js").resolve()
    for name in ("../server.py", "../../sas/errors.py", "/etc/passwd", "", "missing.js"):
        assert static_file(name) is None


def test_frames_need_a_trace_a_positive_rate_and_the_mujoco_world(tmp_path: Path) -> None:
    trace = tmp_path / "run.jsonl"
    for arguments, message in (
        (["--frames", "2"], "give --trace too"),
        (["--frames", "0", "--trace", str(trace)], "--frames must be a positive number"),
        (["--frames", "2", "--trace", str(trace)], "use it with --world mujoco"),
    ):
        run = sas(["run", str(PIZZA), "--quiet", *arguments])
        assert run.returncode == 2, run.stderr
        assert message in run.stderr and "Traceback" not in run.stderr
    assert list(tmp_path.iterdir()) == []  # neither a trace nor a frames file was left
