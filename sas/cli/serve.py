"""``sas serve TRACE.jsonl``: watch a recorded run in a browser, cycle by cycle (exact replay).

Also what ``sas run --serve`` uses (:class:`ServedRun`): the same page, attached to the run as
it goes. Both bind 127.0.0.1 unless ``--host`` says otherwise, print the URL and serve until
Ctrl-C. The server needs the ``web`` extra (aiohttp); it is imported only here, in the handler.
"""

from __future__ import annotations

import argparse
import gc
import sys
from collections.abc import Callable
from types import TracebackType
from typing import Any

from sas.cli.numbers import integer_in
from sas.errors import InputError


def add_server_options(parser: argparse.ArgumentParser) -> None:
    """``--host`` and ``--port``, shared by ``sas serve`` and ``sas run --serve``."""
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to serve the page on (default: %(default)s; another host gets a warning)",
    )
    parser.add_argument(
        "--port",
        type=integer_in(0, 65535),
        default=8765,
        help="port of the page (default: %(default)s; 0: any)",
    )


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "serve",
        help="watch a trace in a browser",
        description="Serve a page showing a JSON Lines trace written by sas run --trace: the "
        "working memory of any cycle (exact replay), the decision log, a node's history and "
        "both arms' Gantt chart. Serves until Ctrl-C.",
    )
    parser.add_argument("file", metavar="TRACE.jsonl", help="trace file")
    add_server_options(parser)
    parser.set_defaults(handler=run)


def web_server() -> Any:
    """The :class:`~sas.web.server.WebServer` class; :class:`InputError` without the extra."""
    try:
        from sas.web.server import WebServer
    except ImportError as error:
        raise InputError(
            f"the browser view needs the web extra ({error.name} is missing): "
            "pip install 'sas[web]'"
        ) from error
    return WebServer


def run(args: argparse.Namespace) -> int:
    from sas.web.session import trace_session

    server_class = web_server()
    session = trace_session(args.file)
    if session.status.state == "error":
        print(f"sas serve: warning: {session.status.message}", file=sys.stderr)
    for note in session.notes:
        print(f"sas serve: warning: {note}", file=sys.stderr)
    with server_class(session, args.host, args.port, _log("serve")) as server:
        print(f"sas serve: {args.file} at {server.url} (Ctrl-C to stop)", flush=True)
        if session.frames is not None:
            frames = f"{len(session.frames)} camera frames from {session.frames.path}"
            print(f"sas serve: {frames}", file=sys.stderr, flush=True)
        server.wait()
    return 0


def _log(command: str) -> Callable[[str], None]:
    def log(text: str) -> None:
        print(f"sas {command}: {text}", file=sys.stderr, flush=True)

    return log


class ServedRun:
    """``sas run --serve`` (``args.serve``): a page of the run while it goes (from entering the
    block) and after it ended (:meth:`finished`), until Ctrl-C; without ``args.serve``,
    nothing. A run that raises shows its error on the page, which stays up until Ctrl-C before
    the error goes on to the terminal."""

    def __init__(
        self, args: argparse.Namespace, executive: Any, world: Any, header: dict[str, Any]
    ) -> None:
        self.args = args
        self.executive = executive
        self.world = world
        self.header = header
        self.session: Any = None
        self.server: Any = None
        self._feed: Any = None

    def __enter__(self) -> ServedRun:
        if not self.args.serve:
            return self
        from sas.web.camera import CameraFeed
        from sas.web.session import LiveFeed, Session

        server_class = web_server()
        # What exists now (the LTM, the executive, its WM) lives as long as the run: the
        # collector need not walk it again every time the page's samples trigger a full
        # collection (a second each on a 10,000-node WM).
        gc.freeze()
        self.session = Session(self.header, self.args.file, live=True)
        self._feed = LiveFeed(self.session, self.executive)
        world = self.world
        if hasattr(world, "kitchen") and hasattr(world, "add_observer"):
            world.add_observer(CameraFeed(self.session, world))
        self.server = server_class(self.session, self.args.host, self.args.port, _log("run"))
        self.server.start()
        print(f"sas run: watch the run at {self.server.url} (Ctrl-C to stop)", flush=True)
        return self

    def then(self, observe: Callable[[Any], None]) -> Callable[[Any], None]:
        """``observe``, and the page's feed too when serving."""
        feed = self._feed
        if feed is None:
            return observe

        def both(report: Any) -> None:
            observe(report)
            feed(report)

        return both

    def finished(self, status: str, reason: str) -> None:
        """The run ended: say so on the page, serve it until Ctrl-C, then stop."""
        if self.server is None:
            return
        self.session.finish(status, reason)
        print(f"sas run: {status}; the page stays at {self.server.url} (Ctrl-C to stop)")
        try:
            self.server.wait()
        finally:
            self.server.stop()

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if self.server is None or error is None:
            return
        try:
            if not isinstance(error, KeyboardInterrupt):
                message = str(error) if isinstance(error, Exception) else repr(error)
                self.session.fail(f"the run failed: {message}")
                print(
                    f"sas run: the run failed: {message}; the page shows the cycles so far at "
                    f"{self.server.url} (Ctrl-C to stop)",
                    file=sys.stderr,
                    flush=True,
                )
                self.server.wait()
        finally:
            self.server.stop()
