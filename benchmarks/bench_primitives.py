"""sas DMP against movement_primitives' DMP on the LASA handwriting data set, in the same run.

For demo 0 of every LASA shape (its own time stamps), both fit 30 basis functions per dimension
and roll out from the demo's start to its goal over the demo's duration at the demo's step.
Printed per shape and as medians: fit time, rollout time (each the best of REPEATS runs, ms),
RMSE to the demonstration and final error (mm), then the worst shape and the speed-up.

Target (issue 4): sas at least 10× faster than the peer (fit + rollout) at no more than the
peer's median RMSE. Run: ``python benchmarks/bench_primitives.py`` (needs the ``bench`` extra).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from movement_primitives.dmp import DMP as PeerDMP

from sas.primitives import DMP
from sas.primitives.lasa import LasaDemo, load_demo, shape_names

BASIS_COUNT = 30
REPEATS = 5


@dataclass(frozen=True)
class Result:
    """One implementation on one shape: times in ms, errors in mm."""

    fit_ms: float
    rollout_ms: float
    rmse_mm: float
    final_mm: float

    @property
    def total_ms(self) -> float:
        return self.fit_ms + self.rollout_ms


def best_time_ms(action: Callable[[], Any]) -> tuple[float, Any]:
    """The fastest of REPEATS runs of ``action`` (ms) and its last result."""
    best, result = np.inf, None
    for _ in range(REPEATS):
        started = time.perf_counter()
        result = action()
        best = min(best, time.perf_counter() - started)
    return 1e3 * best, result


def errors(demo: LasaDemo, positions: np.ndarray) -> tuple[float, float]:
    """RMSE over the demo's samples and the distance of the last sample to the demo's end."""
    count = demo.times_s.shape[0]
    if positions.shape[0] < count:
        raise RuntimeError(f"rollout has {positions.shape[0]} samples, the demo {count}")
    distances = np.linalg.norm(positions[:count] - demo.positions_mm, axis=1)
    return float(np.sqrt(np.mean(distances**2))), float(distances[-1])


def run_sas(demo: LasaDemo) -> Result:
    dt = demo.times_s[-1] / (demo.times_s.shape[0] - 1)
    fit_ms, dmp = best_time_ms(
        lambda: DMP.fit(demo.times_s, demo.positions_mm, n_basis=BASIS_COUNT)
    )
    rollout_ms, trajectory = best_time_ms(lambda: dmp.rollout(dmp.start, dmp.goal, dt))
    return Result(fit_ms, rollout_ms, *errors(demo, trajectory.positions))


def run_peer(demo: LasaDemo) -> Result:
    times, positions = demo.times_s, demo.positions_mm
    dt = times[-1] / (times.shape[0] - 1)

    def fit() -> PeerDMP:
        peer = PeerDMP(n_dims=2, execution_time=times[-1], dt=dt, n_weights_per_dim=BASIS_COUNT)
        peer.imitate(times, positions)
        return peer

    fit_ms, peer = best_time_ms(fit)

    def rollout() -> np.ndarray:
        peer.configure(start_y=positions[0], goal_y=positions[-1])
        return peer.open_loop()[1]

    rollout_ms, rolled = best_time_ms(rollout)
    return Result(fit_ms, rollout_ms, *errors(demo, rolled))


def main() -> None:
    rows: list[tuple[str, Result, Result]] = []
    header = (
        f"{'shape':18s} | {'sas fit':>8s} {'rollout':>8s} {'RMSE':>7s} {'final':>7s} | "
        f"{'peer fit':>8s} {'rollout':>8s} {'RMSE':>7s} {'final':>7s} | {'speed-up':>8s}"
    )
    print("times in ms (best of", REPEATS, "runs), errors in mm;", BASIS_COUNT, "basis functions")
    print(header)
    print("-" * len(header))
    for shape in shape_names():
        demo = load_demo(shape, 0)
        ours, theirs = run_sas(demo), run_peer(demo)
        rows.append((shape, ours, theirs))
        print(
            f"{shape:18s} | {ours.fit_ms:8.3f} {ours.rollout_ms:8.3f} {ours.rmse_mm:7.4f} "
            f"{ours.final_mm:7.4f} | {theirs.fit_ms:8.3f} {theirs.rollout_ms:8.3f} "
            f"{theirs.rmse_mm:7.4f} {theirs.final_mm:7.4f} | "
            f"{theirs.total_ms / ours.total_ms:7.1f}x"
        )

    def median(pick: Callable[[Result], float], index: int) -> float:
        return statistics.median(pick(row[index]) for row in rows)  # type: ignore[arg-type]

    print("-" * len(header))
    medians = {
        name: [median(lambda r, f=field: getattr(r, f), i) for field in
               ("fit_ms", "rollout_ms", "rmse_mm", "final_mm", "total_ms")]
        for name, i in (("sas", 1), ("peer", 2))
    }  # fmt: skip
    ours_m, theirs_m = medians["sas"], medians["peer"]
    print(
        f"{'median':18s} | {ours_m[0]:8.3f} {ours_m[1]:8.3f} {ours_m[2]:7.4f} {ours_m[3]:7.4f} | "
        f"{theirs_m[0]:8.3f} {theirs_m[1]:8.3f} {theirs_m[2]:7.4f} {theirs_m[3]:7.4f} | "
        f"{theirs_m[4] / ours_m[4]:7.1f}x"
    )
    worst_ours = max(rows, key=lambda row: row[1].rmse_mm)
    worst_theirs = max(rows, key=lambda row: row[2].rmse_mm)
    print(f"worst shape sas:  {worst_ours[0]} (RMSE {worst_ours[1].rmse_mm:.4f} mm)")
    print(f"worst shape peer: {worst_theirs[0]} (RMSE {worst_theirs[2].rmse_mm:.4f} mm)")
    speed_up = theirs_m[4] / ours_m[4]
    met = speed_up >= 10.0 and ours_m[2] <= theirs_m[2]
    print(
        f"median fit+rollout: sas {ours_m[4]:.3f} ms, peer {theirs_m[4]:.3f} ms, "
        f"speed-up {speed_up:.1f}x; median RMSE sas {ours_m[2]:.4f} mm vs peer "
        f"{theirs_m[2]:.4f} mm -> target (>= 10x, RMSE <= peer) {'met' if met else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
