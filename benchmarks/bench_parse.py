"""Parse speed of the schema language against bare Lark, and ``sas check`` end to end.

Generates a file of 10,000 schemata of Eq. (3)'s size (groups of one ``add_i(A,O)`` with take and
pour subtasks and its two leaves), then measures in the same run:

* bare Lark: an LALR parse of the same text with a minimal grammar (Lark's default parse tree,
  no transformer, no checks) - the ceiling;
* sas: parse + AST (one pass) + every static check (``LTM.from_text``);
* ``sas check FILE`` in a fresh process, end to end (target < 5 s);
* ``sas check`` on a ~1 MB file of deep and wide schemata (no blow-up: target a few seconds).

Prints schemata/s for both and the ratio (target >= 50 %). Run: ``python benchmarks/bench_parse.py``.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lark import Lark

from sas.ltm import LTM

SCHEMATA = 10_000
REPEATS = 3

MINIMAL_GRAMMAR = r"""
start: statement*
?statement: "arms" NAME ("," NAME)* "." -> arms
          | "objects" NAME ("," NAME)* "." -> objects
          | "schema" "(" term "," "<" [item ("," item)*] ">" "," cond ["," "uses" "(" term ("," term)* ")"] ")" "." -> schema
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


def best_seconds(action: object, repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        action()  # type: ignore[operator]
        times.append(time.perf_counter() - start)
    return min(times)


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
    bare_s = best_seconds(lambda: bare.parse(text))
    sas_s = best_seconds(lambda: LTM.from_text(text, "bench.schema"))
    print(f"file: {count} schemata, {len(text) / 1e6:.2f} MB")
    print(f"bare Lark LALR parse : {count / bare_s:10.0f} schemata/s ({bare_s:.3f} s)")
    print(f"sas parse+AST+checks : {count / sas_s:10.0f} schemata/s ({sas_s:.3f} s)")
    print(f"ratio sas / bare     : {bare_s / sas_s:10.1%} (target >= 50 %)")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.schema"
        path.write_text(text, encoding="utf-8")
        seconds, status = check_seconds(path)
        print(f"sas check end to end : {seconds:10.2f} s, exit {status} (target < 5 s)")
        big = Path(folder) / "large.schema"
        big.write_text(large_file(1_000_000), encoding="utf-8")
        size_mb = big.stat().st_size / 1e6
        seconds, status = check_seconds(big)
        print(f"sas check {size_mb:.1f} MB file: {seconds:10.2f} s, exit {status}")


if __name__ == "__main__":
    main()
