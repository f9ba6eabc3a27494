"""Write your first task in the schema language, check it, and see its decomposition.

A tea task: either arm takes a cup, fills it from the kettle and puts it back. The script
writes ``tea.schema`` and its scene ``tea.scene.toml`` into ``--out`` (default: a temporary
folder), checks the file the way ``sas check`` does, prints the tree ``sas show`` prints, then
runs it in the symbolic world. Run it with ``python examples/write_and_check_task.py``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from sas.cli.main import main as sas
from sas.executive import Executive, RunStatus, run_until_done
from sas.ltm import load_ltm
from sas.ltm.checks import check
from sas.ltm.loader import load_files
from sas.scene import load_scene
from sas.world.symbolic import SymbolicWorld

TEA = """\
arms left, right.
objects cup, kettle.

% Tea is made by either arm: brew(A) leaves the arm A open, so the executive allocates one
% instance per arm and the two compete (winner-takes-all on emphasis).
schema(tea, <(brew(A), true)>, cup.full & cup.placed).

% Take the cup while the hand is free, fill it from the kettle, put it back.
schema(brew(A), <
    (subtask(A,take,cup), A.hand.free),
    (subtask(A,fill,cup), A.cup.taken),
    (subtask(A,place,cup), cup.full & A.cup.taken)
>, cup.placed).

schema(subtask(A,take,O), <>, A.O.taken).
schema(subtask(A,fill,O), <>, O.full, uses(kettle)).
schema(subtask(A,place,O), <>, O.placed).
"""

SCENE = """\
[areas.table]
min_m = [0.30, -0.30]
max_m = [0.55, 0.30]

[arms.left]
home_m = [0.25, 0.30, 0.90]
reaches = ["table"]
facts = ["{A}.hand.free"]   # true at the start
[arms.right]
home_m = [0.25, -0.30, 0.90]
reaches = ["table"]
facts = ["{A}.hand.free"]

[objects.cup]
areas = ["table"]
[objects.kettle]
areas = ["table"]

[actions.take]
duration_s = 1.0
adds = ["{A}.{O}.taken"]
removes = ["{A}.hand.free"]
[actions.fill]
duration_s = 2.0
adds = ["{O}.full"]
[actions.place]
duration_s = 1.0
moves_to = "origin"
adds = ["{A}.hand.free", "{O}.placed"]
removes = ["{A}.{O}.taken"]
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="folder to write tea.schema into (default: temporary)")
    parser.add_argument("--fast", action="store_true", help="(already fast; for the tests)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(args.out or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        schema = folder / "tea.schema"
        schema.write_text(TEA, encoding="utf-8")
        (folder / "tea.scene.toml").write_text(SCENE, encoding="utf-8")

        # 1. Check it: the same diagnostics `sas check tea.schema` prints.
        ltm, diagnostics = check(load_files([schema]))
        for diagnostic in diagnostics:
            print(diagnostic)
        if ltm is None:
            return 1
        print(f"{schema.name}: {len(ltm.schemas)} schemata, no errors")

        # 2. Its decomposition tree, as `sas show tea.schema tea` prints it.
        sas(["show", str(schema), "tea"])

        # 3. Run it in the symbolic world and check that it finishes.
        ltm = load_ltm(schema)
        world = SymbolicWorld(load_scene(folder / "tea.scene.toml"), seed=0)
        result = run_until_done(Executive(ltm, world))
        print(f"symbolic run: {result.status.value} in {result.time_s:.1f} s")
        return 0 if result.status is RunStatus.DONE else 1


if __name__ == "__main__":
    sys.exit(main())
