"""The browser view under load: a 10,000-node WM live, and a ~3,000-cycle MuJoCo trace.

Live (the WM of ``bench_wm.py`` with K = 909: 10,001 nodes, every hand moving every cycle, so
every behaviour's σ, λ, e and the contention change every cycle, the worst case for "send the
changes"): the executive's cycle rate alone, with the page's feed (a trace line per cycle, the
rows at most 10 times a second), and with a page in headless Chromium attached; the cost of the
rows against ``WorkingMemory.snapshot`` (the peer); one update's size against the whole tree's;
and how long the page takes to take an update in.

Trace (``--trace``, e.g. a MuJoCo run of the learned pizza): reading it, replaying every cycle
into the index, the WM of a random cycle from the index against ``Trace.wm_at`` (what ``sas
replay --cycle K`` does, the peer), a node's history, and in the browser the first WM and a
scrub to a random cycle.

Run: ``python benchmarks/bench_web.py --trace robot.jsonl [--seconds S] [--no-browser]``.
"""

from __future__ import annotations

import argparse
import gc
import json
import random
import statistics
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_wm import BenchWorld, bench_ltm_text

from sas.executive import Executive
from sas.ltm import ltm_from_text
from sas.trace import load_trace, trace_header
from sas.web.chromium import CHROMIUM_PATH, HEADLESS_ARGS
from sas.web.rows import wm_rows
from sas.web.sample import sample_wm
from sas.web.server import WebServer
from sas.web.session import LiveFeed, Session, trace_session
from sas.web.views import Viewer

TASKS = 909


def bench_executive() -> tuple[Executive, BenchWorld]:
    world = BenchWorld(TASKS)
    executive = Executive(ltm_from_text(bench_ltm_text(TASKS), "<bench>"), world)
    for _ in range(3):
        executive.cycle()
        world.advance(0.01)
    return executive, world


def cycles_per_s(executive: Executive, world: BenchWorld, seconds: float, then: Any) -> float:
    count, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        report = executive.cycle()
        world.advance(0.01)
        if then is not None:
            then(report)
        count += 1
    return count / (time.perf_counter() - start)


def mean_s(step: Callable[[], object], times: int) -> float:
    start = time.perf_counter()
    for _ in range(times):
        step()
    return (time.perf_counter() - start) / times


@contextmanager
def chromium() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as profile, sync_playwright() as playwright:
        context = playwright.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM_PATH, headless=True, args=list(HEADLESS_ARGS)
        )
        context.set_default_timeout(60_000)
        try:
            yield context
        finally:
            context.close()


def live(seconds: float, browser: bool) -> None:
    executive, world = bench_executive()
    gc.freeze()  # as sas run --serve does once the run is built
    nodes = len(executive.wm)
    session = Session(trace_header(executive, "bench", 0), "<bench>", live=True)
    feed = LiveFeed(session, executive)
    viewer = Viewer(session)

    def fed_and_sent(report: Any) -> None:
        feed(report)
        viewer.catch_up()  # what the server makes of it for a page, less the JSON and sending

    rates: dict[str, list[float]] = {"alone": [], "no page": [], "watching": []}
    for _ in range(3):  # interleaved, the medians: the machine is noisy
        rates["alone"].append(cycles_per_s(executive, world, seconds / 3, None))
        rates["no page"].append(cycles_per_s(executive, world, seconds / 3, feed))
        session.watching = 1  # as the server says when a page is open
        rates["watching"].append(cycles_per_s(executive, world, seconds / 3, fed_and_sent))
        session.watching = 0
    alone, fed, watched = (statistics.median(rates[key]) for key in rates)
    print(f"live, {nodes} nodes, every hand moving every cycle")
    print(
        f"  cycles/s alone {alone:.1f}; with the page's feed (a line a cycle), no page "
        f"{fed:.1f} (ratio {fed / alone:.2f}), sampled and diffed for a page (no server) "
        f"{watched:.1f} "
        f"(ratio {watched / alone:.2f})"
    )
    kept(executive, world)
    sample_s = mean_s(lambda: sample_wm(executive.wm), 5)
    rows_s = mean_s(lambda: wm_rows(executive.wm), 5)
    snapshot_s = mean_s(executive.wm.snapshot, 3)
    print(
        f"  a sample of the WM {sample_s * 1e3:.1f} ms; its rows {rows_s * 1e3:.1f} ms; "
        f"snapshot (peer) {snapshot_s * 1e3:.1f} ms, {snapshot_s / sample_s:.1f}x the sample"
    )
    viewer = Viewer(session)
    whole = viewer.wm(0, 0.0, sample_wm(executive.wm))
    whole_bytes = len(json.dumps(whole, separators=(",", ":")))
    for _ in range(10):  # a tenth of a second of a 100 Hz run
        executive.cycle()
        world.advance(0.01)
    start = time.perf_counter()
    update = viewer.wm(1, 0.1, sample_wm(executive.wm))
    update_bytes = len(json.dumps(update, separators=(",", ":")))
    spent = time.perf_counter() - start
    print(
        f"  first message (whole tree) {whole_bytes / 1e6:.2f} MB; an update after 10 cycles: "
        f"{len(update['shapes'])} shapes, {len(update['behaviours'])} behaviours' values, "
        f"{update_bytes / 1e6:.2f} MB ({update_bytes / whole_bytes:.0%}); "
        f"sample + changes + JSON {spent * 1e3:.0f} ms"
    )
    world.moving = False
    executive.cycle()
    executive.cycle()
    viewer.wm(2, 0.2, sample_wm(executive.wm))
    executive.cycle()
    quiet = viewer.wm(3, 0.3, sample_wm(executive.wm))
    quiet_bytes = len(json.dumps(quiet, separators=(",", ":")))
    print(
        f"  an update when the hands stand still: {len(quiet['shapes'])} shapes, "
        f"{len(quiet['behaviours'])} values, {quiet_bytes} B"
    )
    world.moving = True
    if browser:
        live_in_browser(executive, world, session, feed, seconds)


def kept(executive: Executive, world: BenchWorld, cycles: int = 200) -> None:
    """What a session keeps in memory per cycle of a live run (its lines go to disk): the
    memory grown over ``cycles`` cycles with the feed less that grown without it (the
    executive's own working arrays, alive at the end of either)."""
    session = Session(trace_header(executive, "bench", 0), "<bench>", live=True)
    feed = LiveFeed(session, executive)
    feed(executive.cycle())
    grown = []
    for then in (None, feed):
        tracemalloc.start()
        before = tracemalloc.get_traced_memory()[0]
        for _ in range(cycles):
            world.advance(0.01)
            report = executive.cycle()
            if then is not None:
                then(report)
        grown.append(tracemalloc.get_traced_memory()[0] - before)
        tracemalloc.stop()
    on_disk = session.lines.bytes_on_disk / (cycles + 1)
    print(
        f"  memory a session keeps per cycle: {(grown[1] - grown[0]) / cycles:.0f} B "
        f"(the executive alone grew {grown[0] / cycles:.0f} B a cycle, working arrays); "
        f"its line, on disk: {on_disk / 1e3:.1f} kB"
    )


def live_in_browser(
    executive: Executive, world: BenchWorld, session: Session, feed: LiveFeed, seconds: float
) -> None:
    """The run with a page in Chromium attached against the same run alone, interleaved."""
    rates: dict[str, list[float]] = {"alone": [], "served": []}
    updates: list[float] = []
    with WebServer(session, port=0, log=lambda _: None) as server, chromium() as browser:
        page = browser.new_page()
        page.goto(server.url)
        feed(executive.cycle())
        page.wait_for_selector("#wm .node")
        for _ in range(3):
            rates["alone"].append(cycles_per_s(executive, world, seconds, None))
            before = page.evaluate("window.sasStats.updates")
            start = time.perf_counter()
            rates["served"].append(cycles_per_s(executive, world, seconds, feed))
            time.sleep(0.3)  # the last update on its way
            took = page.evaluate("window.sasStats.updates") - before
            updates.append(took / (time.perf_counter() - start))
        stats = page.evaluate("window.sasStats")
        nodes_shown = page.locator("#wm .node").count()
    alone, served = (statistics.median(rates[key]) for key in rates)
    per_update = stats["totalMs"] / max(1, stats["updates"])
    print(
        f"  served, a page in Chromium: {served:.1f} cycles/s against {alone:.1f} alone in the "
        f"same run (ratio {served / alone:.2f}, a slowdown of {alone / served:.2f}x); "
        f"{statistics.median(updates):.1f} updates/s reached the page "
        f"({', '.join(f'{u:.1f}' for u in updates)}), {per_update:.0f} ms each to take in, "
        f"{stats['maxMs']:.0f} ms at most; {nodes_shown} node lines shown"
    )


def trace(path: Path, browser: bool) -> None:
    start = time.perf_counter()
    session = trace_session(path)
    read_s = time.perf_counter() - start
    last = len(session.lines) - 1
    start = time.perf_counter()
    session.index.advance(last)
    index_s = time.perf_counter() - start
    tracemalloc.start()
    measured = trace_session(path)
    measured.index.advance(last)
    index_bytes = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    nodes = max(len(session.index.rows_at(cycle)) for cycle in range(0, last + 1, 50))
    print(f"trace {path}: {last + 1} cycles, at most {nodes} nodes")
    print(
        f"  read {read_s:.2f} s; replay every cycle into the index {index_s:.2f} s "
        f"({index_s / (last + 1) * 1e3:.2f} ms a cycle), index and lines {index_bytes / 1e6:.1f} MB"
    )
    rng = random.Random(0)
    cycles = [rng.randrange(last + 1) for _ in range(300)]
    start = time.perf_counter()
    for cycle in cycles:
        session.index.rows_at(cycle)
    at_s = (time.perf_counter() - start) / len(cycles)
    replayed = load_trace(path)
    peer = [rng.randrange(last + 1) for _ in range(3)]
    start = time.perf_counter()
    for cycle in peer:
        replayed.wm_at(cycle)
    peer_s = (time.perf_counter() - start) / len(peer)
    print(
        f"  WM of a random cycle: index {at_s * 1e3:.2f} ms; Trace.wm_at (peer) "
        f"{peer_s * 1e3:.0f} ms; ratio {peer_s / at_s:.0f}x"
    )
    start = time.perf_counter()
    session.index.history(1)  # the root task, alive the whole run
    print(f"  a node's history over the whole run {(time.perf_counter() - start) * 1e3:.0f} ms")
    if browser:
        trace_in_browser(path, last, rng)


def trace_in_browser(path: Path, last: int, rng: random.Random) -> None:
    wait = "k => document.getElementById('cycle-label').textContent.startsWith(`cycle ${k} `)"
    with (
        WebServer(trace_session(path), port=0, log=lambda _: None) as server,
        chromium() as browser,
    ):
        page = browser.new_page()
        start = time.perf_counter()
        page.goto(server.url)
        page.wait_for_function(wait, arg=0)
        page.wait_for_selector("#gantt rect.bar")
        first_s = time.perf_counter() - start
        spent = []
        for _ in range(30):
            cycle = rng.randrange(1, last + 1)
            start = time.perf_counter()
            page.locator("#cycle").fill(str(cycle))
            page.wait_for_function(wait, arg=cycle)
            spent.append(time.perf_counter() - start)
        bars = page.locator("#gantt rect.bar").count()
        decisions = page.locator("#decisions tbody tr").count()
    print(
        f"  in Chromium: first WM and Gantt chart {first_s:.2f} s; a scrub to a random cycle "
        f"{statistics.median(spent) * 1e3:.0f} ms median, {max(spent) * 1e3:.0f} ms at most; "
        f"{bars} bars, {decisions} decisions listed"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="time per measurement")
    parser.add_argument("--trace", type=Path, help="a long trace, e.g. of a MuJoCo run")
    parser.add_argument("--no-browser", action="store_true", help="skip the Chromium figures")
    args = parser.parse_args()
    live(args.seconds, not args.no_browser)
    if args.trace is not None:
        trace(args.trace, not args.no_browser)


if __name__ == "__main__":
    main()
