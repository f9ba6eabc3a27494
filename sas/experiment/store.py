"""An experiment's output folder: one file per finished trial (resume), and the results.

Layout of ``OUT/``::

    config.json                 the experiment's configuration (a resumed run must match it)
    trials/<condition>-<seed>.json   one finished trial each, written when it finishes
    results.csv, results.json   every trial and the table, written at the end

Every file is written atomically (:mod:`sas.io.atomic`), so an interrupted experiment leaves
only whole trial files behind; running it again with the same ``--out`` keeps them and runs the
rest. A folder whose ``config.json`` differs from the new configuration is refused rather than
mixed.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from sas.errors import InputError
from sas.experiment.trial import Condition, TrialResult
from sas.io.atomic import write_atomic

CSV_FIELDS = (
    "condition",
    "seed",
    "arms",
    "status",
    "success",
    "time_s",
    "lower_bound_s",
    "chain_s",
    "hold_s",
    "contact_episodes",
    "cycles",
    "wall_s",
    "reason",
    "failure",
)


class ResultStore:
    """The output folder of one experiment (see the module docstring)."""

    def __init__(self, folder: str | Path, config: dict[str, Any]) -> None:
        self.folder = Path(folder)
        self.config = config
        self.trials = self.folder / "trials"

    def open(self) -> None:
        """Create the folder, or check that an existing one holds the same configuration."""
        saved = self.folder / "config.json"
        if saved.is_file():
            try:
                previous = json.loads(saved.read_text(encoding="utf-8"))
            except (OSError, json.JSONDecodeError) as error:
                raise InputError(f"{saved}: unreadable ({error})") from error
            if previous != self.config:
                raise InputError(
                    f"{self.folder} holds trials of another configuration "
                    f"({_difference(previous, self.config)}); choose another --out"
                )
        self.trials.mkdir(parents=True, exist_ok=True)
        write_atomic(saved, json.dumps(self.config, indent=1, sort_keys=True) + "\n")

    def finished(self) -> dict[tuple[Condition, int], TrialResult]:
        """The trials already in the folder, by (condition, seed)."""
        found: dict[tuple[Condition, int], TrialResult] = {}
        for path in sorted(self.trials.glob("*.json")):
            try:
                result = TrialResult.from_data(json.loads(path.read_text(encoding="utf-8")))
            except (OSError, json.JSONDecodeError, KeyError, ValueError, TypeError) as error:
                raise InputError(f"{path}: not a trial result ({error}); delete it") from error
            found[(result.condition, result.seed)] = result
        return found

    def save(self, result: TrialResult) -> None:
        """Keep one finished trial."""
        path = self.trials / f"{result.condition.value}-{result.seed}.json"
        write_atomic(path, json.dumps(result.to_data(), indent=1) + "\n")

    def write_results(self, results: Sequence[TrialResult], table: dict[str, Any]) -> None:
        """``results.csv`` (one row per trial) and ``results.json`` (trials and table)."""
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
        writer.writeheader()
        for r in results:
            writer.writerow(
                {
                    "condition": r.condition.value,
                    "seed": r.seed,
                    "arms": "+".join(r.arms),
                    "status": r.status,
                    "success": int(r.success),
                    "time_s": f"{r.time_s:.2f}",
                    "lower_bound_s": f"{r.bound.bound_s:.2f}",
                    "chain_s": f"{r.bound.chain_s:.2f}",
                    "hold_s": f"{r.bound.hold_s:.2f}",
                    "contact_episodes": r.contact_episodes,
                    "cycles": r.cycles,
                    "wall_s": f"{r.wall_s:.2f}",
                    "reason": r.reason,
                    "failure": r.failure_reason,
                }
            )
        write_atomic(self.folder / "results.csv", buffer.getvalue())
        document = {
            "config": self.config,
            "table": table,
            "failed": [
                {"condition": r.condition.value, "seed": r.seed, "reason": r.failure_reason}
                for r in results
                if not r.success
            ],
            "trials": [r.to_data() for r in results],
        }
        write_atomic(self.folder / "results.json", json.dumps(document, indent=1) + "\n")


def _difference(previous: Any, new: dict[str, Any]) -> str:
    if not isinstance(previous, dict):
        return "not a configuration"
    keys = sorted(k for k in set(previous) | set(new) if previous.get(k) != new.get(k))
    return ", ".join(f"{k}: {previous.get(k)!r} -> {new.get(k)!r}" for k in keys)
