"""Interactive replay: step through a trace with typed commands (``sas replay TRACE``).

Commands come one per line from any text stream, so a session can be piped in and tested::

    n [K] | next [K] | <empty>   forward K cycles (1)
    b [K] | back [K]             back K cycles (1)
    j K | jump K                 go to cycle K (``end`` for the last)
    h NODE | history NODE        a node's history (NODE: id, #id or task string)
    w | wm                       show the current cycle again
    ? | help                     this list
    q | quit                     stop (so does the end of input)

Each move prints the cycle's WM tree (states, truth values, μ, λ, e, held resources, last
contention), what runs on each arm, and the decisions logged in that cycle.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from rich.console import Console
from rich.markup import escape

from sas.errors import InputError
from sas.viz.replay_cursor import TraceCursor
from sas.viz.trace_frames import TraceFrame
from sas.viz.wm_tree import node_markup, wm_tree

HELP = __doc__.split("::", 1)[1].split("Each move", 1)[0].rstrip() if __doc__ else ""


class ReplayShell:
    """Reads commands, moves a :class:`TraceCursor`, prints to a rich console."""

    def __init__(self, cursor: TraceCursor, console: Console, start: int = 0) -> None:
        self.cursor = cursor
        self.console = console
        self.cycle = start
        self._commands: dict[str, Callable[[str], None]] = {
            "n": self._next,
            "next": self._next,
            "b": self._back,
            "back": self._back,
            "j": self._jump,
            "jump": self._jump,
            "h": self._history,
            "history": self._history,
            "w": lambda _: self.show(),
            "wm": lambda _: self.show(),
            "?": lambda _: self.console.print(HELP, markup=False),
            "help": lambda _: self.console.print(HELP, markup=False),
        }

    def run(self, lines: Iterable[str], prompt: Callable[[], None] | None = None) -> None:
        """Show the start cycle, then obey each line until ``quit`` or the end of ``lines``."""
        self.show()
        if prompt is not None:
            prompt()
        for line in lines:
            words = line.split(maxsplit=1)
            name = words[0].lower() if words else "n"
            argument = words[1] if len(words) > 1 else ""
            if name in ("q", "quit", "exit"):
                return
            command = self._commands.get(name)
            if command is None:
                self.console.print(f"unknown command {escape(name)!r}; type ? for help")
            else:
                try:
                    command(argument)
                except InputError as error:
                    self.console.print(f"[red]{escape(str(error))}[/red]")
            if prompt is not None:
                prompt()

    def show(self) -> None:
        """Print the current cycle."""
        frame = self.cursor.frame(self.cycle)
        self.console.rule(f"cycle {frame.cycle}  t={frame.time_s:.3f} s")
        self.console.print(wm_tree(frame.snapshot, frame.marks))
        self._arms(frame)
        for decision in frame.decisions:
            self.console.print(f"  decision: {escape(decision.reason)}", soft_wrap=True)
        if frame.report.outcome.value != "running":
            self.console.print(f"  run outcome: {frame.report.outcome.value}")

    def _arms(self, frame: TraceFrame) -> None:
        running = frame.running_on()
        arms = self.cursor.trace.header.get("config", {}).get("arms") or sorted(running)
        parts = [f"{arm}: {escape(running.get(arm, 'idle'))}" for arm in arms]
        self.console.print("  arms: " + "   ".join(parts))

    def _count(self, argument: str) -> int:
        if not argument:
            return 1
        if not argument.strip().isdigit():
            raise InputError(f"not a number of cycles: {argument!r}")
        return int(argument)

    def _next(self, argument: str) -> None:
        target = self.cycle + self._count(argument)
        try:
            self.cursor.frame(target)
        except InputError:
            target = self.cursor.last_cycle
            if target <= self.cycle:
                self.console.print(f"cycle {self.cycle} is the last one")
                return
        self.cycle = target
        self.show()

    def _back(self, argument: str) -> None:
        if self.cycle == 0:
            self.console.print("cycle 0 is the first one")
            return
        self.cycle = max(self.cycle - self._count(argument), 0)
        self.show()

    def _jump(self, argument: str) -> None:
        text = argument.strip().lower()
        if text in ("end", "last", "$"):
            self.cycle = self.cursor.last_cycle
        elif text.isdigit():
            self.cursor.frame(int(text))
            self.cycle = int(text)
        else:
            raise InputError(f"jump needs a cycle number or 'end', not {argument!r}")
        self.show()

    def _history(self, argument: str) -> None:
        if not argument.strip():
            raise InputError("history needs a node: its id (12 or #12) or task string")
        node_id = self.cursor.find(argument, self.cycle)
        entries = self.cursor.history(node_id)
        if not entries:
            raise InputError(f"node #{node_id} never appears in the trace")
        self.console.rule(f"history of #{node_id}")
        for entry in entries:
            self.console.print(f"cycle {entry.cycle}  t={entry.time_s:.3f} s", style="bold")
            if entry.info is not None:
                self.console.print("  " + node_markup(entry.info))
            for event in entry.events:
                self.console.print(f"  - {escape(event)}", soft_wrap=True)
