"""Where trials run: local worker processes (the default) or a Ray cluster.

Both backends run the same pure function, :func:`sas.experiment.trial.run_trial`, on
``(condition, seed)`` jobs and hand each result to ``on_result`` as it arrives (in completion
order; callers sort). Thread counts of the numerical libraries are pinned to one in every worker
(``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS``, ``MKL_NUM_THREADS`` and friends), so a trial's
numerics do not depend on how many threads a backend's worker happens to get, and trials do not
oversubscribe the cores they share.

* :class:`LocalBackend` uses a :class:`concurrent.futures.ProcessPoolExecutor` with the
  ``spawn`` start method (a fresh interpreter per worker: no MuJoCo or OpenGL state is forked),
  the pinned variables set in the workers' environment before they start.
* :class:`RayBackend` (the optional ``cluster`` extra) connects to ``address`` (a running
  cluster, ``ray start --head`` or ``auto``) or starts a local Ray instance, and runs each trial
  as a one-CPU task with the pinned variables in its runtime environment.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from typing import Any, Protocol

from sas.errors import InputError
from sas.experiment.trial import Condition, TrialConfig, TrialResult, prepare_worker, run_trial

#: Environment variables that pin the numerical libraries to one thread.
PINNED_THREADS: dict[str, str] = {
    name: "1"
    for name in (
        "OMP_NUM_THREADS",
        "OPENBLAS_NUM_THREADS",
        "MKL_NUM_THREADS",
        "BLIS_NUM_THREADS",
        "VECLIB_MAXIMUM_THREADS",
        "NUMEXPR_NUM_THREADS",
    )
}

Job = tuple[Condition, int]
OnResult = Callable[[TrialResult], None]


class Backend(Protocol):
    """Runs trials of one config and reports each result as it finishes."""

    def run(self, config: TrialConfig, jobs: Sequence[Job], on_result: OnResult) -> None:
        """Run every job; call ``on_result`` once per finished trial."""
        ...


@contextlib.contextmanager
def pinned_environment() -> Iterator[None]:
    """Set :data:`PINNED_THREADS` in this process's environment (inherited by workers started
    inside the block), restoring the previous values afterwards."""
    saved = {name: os.environ.get(name) for name in PINNED_THREADS}
    os.environ.update(PINNED_THREADS)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _run_job(config: TrialConfig, condition: Condition, seed: int) -> TrialResult:
    """A worker's entry point (module level, so it pickles)."""
    return run_trial(config, condition, seed)


class LocalBackend:
    """Trials in ``workers`` local processes (see the module docstring).

    Each process imports what a trial runs as it starts (:func:`prepare_worker`). They start
    with the first :meth:`run`, or earlier with :meth:`start`, so that they do it while this
    process does something else first; :meth:`run` shuts them down when its trials are done,
    :meth:`close` if no run came.
    """

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise InputError(f"--workers must be at least 1, not {workers}")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    def start(self, world: str, at_most: int) -> None:
        """Start up to ``at_most`` workers now, each importing a trial's modules and finding
        the factory of ``world`` (~1 s of a fresh interpreter's first trial otherwise)."""
        if self._pool is not None:
            return
        count = max(1, min(self.workers, at_most))
        with pinned_environment():
            self._pool = self._new_pool(count, world)
            for _ in range(count):
                self._pool.submit(int)  # each submission starts a worker while none is idle

    def close(self) -> None:
        """Shut down workers that :meth:`start` started and no :meth:`run` used."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def run(self, config: TrialConfig, jobs: Sequence[Job], on_result: OnResult) -> None:
        if not jobs:
            self.close()
            return
        with pinned_environment():
            pool = self._pool or self._new_pool(min(self.workers, len(jobs)), config.world)
            self._pool = None
            with pool:
                futures = [
                    pool.submit(_run_job, config, condition, seed) for condition, seed in jobs
                ]
                for future in as_completed(futures):
                    on_result(future.result())

    @staticmethod
    def _new_pool(workers: int, world: str) -> ProcessPoolExecutor:
        """``workers`` fresh processes, each prepared for trials in ``world`` as it starts."""
        return ProcessPoolExecutor(
            max_workers=workers,
            mp_context=get_context("spawn"),
            initializer=prepare_worker,
            initargs=(world,),
        )


class RayBackend:
    """Trials as Ray tasks on a cluster at ``address`` or a local instance (module docstring).

    ``num_cpus`` bounds a local instance (ignored when connecting to a cluster).
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        self.address = address
        self.num_cpus = num_cpus

    def run(self, config: TrialConfig, jobs: Sequence[Job], on_result: OnResult) -> None:
        if not jobs:
            return
        ray = _import_ray()
        started_here = not ray.is_initialized()
        if started_here:
            options: dict[str, Any] = {
                "include_dashboard": False,
                "log_to_driver": False,
                "runtime_env": {"env_vars": dict(PINNED_THREADS)},
            }
            if self.address is not None:
                options["address"] = self.address
            elif self.num_cpus is not None:
                options["num_cpus"] = self.num_cpus
            ray.init(**options)
        try:
            remote = ray.remote(num_cpus=1, runtime_env={"env_vars": dict(PINNED_THREADS)})(
                _run_job
            )
            pending = [remote.remote(config, condition, seed) for condition, seed in jobs]
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for reference in done:
                    on_result(ray.get(reference))
        finally:
            if started_here:
                ray.shutdown()


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as error:
        raise InputError(
            "the Ray backend needs Ray: pip install 'sas[cluster]' (or use --backend local)"
        ) from error
    return ray


@contextlib.contextmanager
def started(backend: Backend, world: str, at_most: int) -> Iterator[Backend]:
    """``backend`` with its local workers started now (:meth:`LocalBackend.start`), for a
    caller with something to do before its trials (teaching them), and shut down at the end if
    no run used them; another backend as it is."""
    local = backend if isinstance(backend, LocalBackend) else None
    if local is not None:
        local.start(world, at_most)
    try:
        yield backend
    finally:
        if local is not None:
            local.close()


def make_backend(name: str, workers: int, address: str | None = None) -> Backend:
    """The backend called ``name`` (``local`` or ``ray``)."""
    if name == "local":
        if address is not None:
            raise InputError("--address is for --backend ray")
        return LocalBackend(workers)
    if name == "ray":
        return RayBackend(address, num_cpus=workers)
    raise InputError(f"unknown backend {name!r} (backends: local, ray)")
