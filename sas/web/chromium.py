"""Where the headless Chromium that shows a sas page is, and the flags it is started with.

The browser tests, ``benchmarks/bench_web.py`` and ``docs/make_images.py`` all drive Debian's
Chromium through Playwright (never a browser of Playwright's own). On a machine with no
network but loopback, Chromium must not try to reach its update, sync or QUIC services, or it
stalls and logs refused connections; these flags keep it to the page it is given.
"""

from __future__ import annotations

import os

#: The Chromium executable: ``$SAS_CHROMIUM``, else Debian's ``/usr/bin/chromium``.
CHROMIUM_PATH = os.environ.get("SAS_CHROMIUM", "/usr/bin/chromium")

#: Flags for a headless Chromium that talks to nothing but the page on 127.0.0.1.
HEADLESS_ARGS: tuple[str, ...] = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
