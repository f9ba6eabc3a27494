"""Parse speed of the schema language against bare Lark, and ``sas check`` end to end.

Generates a file of 10,000 schemata of Eq. (3)'s size (groups of one ``add_i(A,O)`` with take and
pour subtasks and its two leaves), then measures in the same run:

* bare Lark: an LALR parse of the same text with a minimal grammar (Lark's default parse tree,
  no transformer, no checks) - the ceiling;
* sas: parse + AST (one pass) + every static check (``ltm_from_text``, which pauses the cyclic
  garbage collector while it allocates); the pair is timed once as a user runs them and once
  with the collector paused for both, to show what is left of the comparison;
* ``sas check FILE`` in a fresh process, end to end (target < 5 s);
* ``sas check`` on 1 MB of such schemata, and on 0.25, 0.5 and 1 MB of a stress file (a long
  decomposition chain, wide bodies, thousands of heads of one functor, terms and conditions
  nested 30-40 levels): seconds per MB must stay constant (no blow-up).

Prints schemata/s for both and the ratio (target >= 50 %).
Run: ``python benchmarks/bench_parse.py``.
"""

from __future__ import annotations

import gc
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from lark import Lark

from sas.ltm import ltm_from_text

SCHEMATA = 10_000
REPEATS = 5

MINIMAL_GRAMMAR = r"""
start: statement*
?statement: "arms" NAME ("," NAME)* "." -> arms
          | "objects" NAME ("," NAME)* "." -> objects
          | "schema" "(" term "," "<" [item ("," item)*] ">" "," cond [uses] ")" "." -> schema
uses: "," "uses" "(" term ("," term)* ")"
item: "(" term "," cond ")"
?term: VAR | NAME | NAME "(" term ("," term)* ")" -> compound
?cond: conj ("|" conj)*
?conj: neg ("&" neg)*
?neg: "!" neg | atom | "(" cond ")"
atom: (NAME | VAR) ("." (NAME | VAR))*
NAME: /[a-z][A-Za-z0-9_]*/
VAR: /[A-Z_][A-Za-z0-9_]*/
%ignore /[ \t\r\n]+/
%ignore /%[^\n]*/
"""


def generated_file(schemata: int) -> str:
    """``schemata`` schemata (rounded up to a multiple of 3) shaped like Eq. (3)."""
    lines = ["arms left, right.", "objects pizza, tomato, oil, cheese, basil."]
    for i in range((schemata + 2) // 3):
        lines.append(
            f"schema(add_{i}(A,O), <(step_{i}(A,take,O), A.hand.free), "
            f"(step_{i}(A,pour,O), A.O.taken)>, O.used)."
        )
        lines.append(f"schema(step_{i}(A,take,O), <>, A.O.taken).")
        lines.append(f"schema(step_{i}(A,pour,O), <>, O.used, uses(pizza)).")
    return "\n".join(lines) + "\n"


def large_file(target_bytes: int) -> str:
    """About ``target_bytes`` of schemata: one long decomposition chain, wide bodies, many
    heads sharing a functor, and deeply nested (but legal) terms and conditions."""
    lines = ["arms left, right.", "objects pizza, tomato."]
    nested_term = "f(" * 30 + "X" + ")" * 30
    nested_cond = "!(" * 20 + "X.ok" + ")" * 20
    size = 0
    i = 0
    while size < target_bytes:
        body = ", ".join(f"(leaf(X,k{i}_{j},{nested_term}), {nested_cond})" for j in range(8))
        line = f"schema(chain_{i}(X), <(chain_{i + 1}(X), X.ready), {body}>, X.done_{i})."
        lines.append(line)
        for j in range(8):
            lines.append(f"schema(leaf(X,k{i}_{j},Y), <>, X.done_{i} & X.ok).")
        size += len(line) + 8 * 40
        i += 1
    lines.append(f"schema(chain_{i}(X), <>, X.ready).")
    return "\n".join(lines) + "\n"


def best_seconds(actions: dict[str, Callable[[], object]], gc_paused: bool) -> dict[str, float]:
    """Best of REPEATS CPU times of each action, interleaved so that load noise hits all.

    CPU time (not wall time) because the machine is shared: other processes then slow both
    sides less unevenly.
    """
    best = dict.fromkeys(actions, float("inf"))
    for _ in range(REPEATS):
        for name, action in actions.items():
            gc.collect()
            if gc_paused:
                gc.disable()
            start = time.process_time()
            action()
            best[name] = min(best[name], time.process_time() - start)
            gc.enable()
    return best


def check_seconds(path: Path) -> tuple[float, int]:
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "sas.cli.main", "check", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    return time.perf_counter() - start, result.returncode


def main() -> None:
    text = generated_file(SCHEMATA)
    count = text.count("schema(")
    bare = Lark(MINIMAL_GRAMMAR, parser="lalr")
    actions: dict[str, Callable[[], object]] = {
        "bare": lambda: bare.parse(text),
        "sas": lambda: ltm_from_text(text, "bench.schema"),
    }
    print(f"file: {count} schemata, {len(text) / 1e6:.2f} MB")
    for label, paused in (("as run", False), ("both with gc paused", True)):
        best = best_seconds(actions, paused)
        bare_s, sas_s = best["bare"], best["sas"]
        print(f"[{label}]")
        print(f"  bare Lark LALR parse : {count / bare_s:8.0f} schemata/s ({bare_s:.3f} CPU s)")
        print(f"  sas parse+AST+checks : {count / sas_s:8.0f} schemata/s ({sas_s:.3f} CPU s)")
        print(f"  ratio sas / bare     : {bare_s / sas_s:8.1%} (target >= 50 %)")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.schema"
        path.write_text(text, encoding="utf-8")
        seconds, status = check_seconds(path)
        print(f"sas check end to end : {seconds:10.2f} s, exit {status} (target < 5 s)")
        plain = Path(folder) / "plain.schema"
        plain.write_text(generated_file(int(SCHEMATA * 1.0e6 / len(text))), encoding="utf-8")
        seconds, status = check_seconds(plain)
        size_mb = plain.stat().st_size / 1e6
        print(
            f"sas check {size_mb:4.2f} MB of Eq. (3)-sized schemata: {seconds:6.2f} s, "
            f"exit {status}"
        )
        for megabytes in (0.25, 0.5, 1.0):
            big = Path(folder) / "large.schema"
            big.write_text(large_file(int(megabytes * 1_000_000)), encoding="utf-8")
            size_mb = big.stat().st_size / 1e6
            seconds, status = check_seconds(big)
            print(
                f"sas check {size_mb:4.2f} MB deep/wide file: {seconds:6.2f} s, exit {status}, "
                f"{seconds / size_mb:5.2f} s/MB (constant s/MB = linear)"
            )


if __name__ == "__main__":
    main()
