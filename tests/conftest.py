"""Shared test set-up: Hypothesis profiles, and MuJoCo's OpenGL platform.

``dev`` (default, ~100 examples) for the edit-test loop, ``ci`` (~1,000 examples, selected by
``.ci/run`` through ``HYPOTHESIS_PROFILE=ci``) and ``soak`` (>= 10,000, run by hand). No profile
has a deadline: the machine is a noisy 2-core box and timing is measured in ``benchmarks/``.
The tests are a program of their own, so they choose ``MUJOCO_GL`` as the ``sas`` command does
(:data:`sas.cli.main.DEFAULT_MUJOCO_GL`), before anything imports MuJoCo.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

from sas.cli.main import DEFAULT_MUJOCO_GL

os.environ.setdefault("MUJOCO_GL", DEFAULT_MUJOCO_GL)

settings.register_profile("dev", max_examples=100, deadline=None)
settings.register_profile(
    "ci", max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "soak", max_examples=10_000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))
