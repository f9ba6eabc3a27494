"""``import sas.testing`` without Hypothesis says which extra installs it."""

from __future__ import annotations

import subprocess
import sys


def test_import_without_hypothesis_names_the_test_extra() -> None:
    code = (
        "import sys; sys.modules['hypothesis'] = None\n"
        "try:\n"
        "    import sas.testing\n"
        "except ImportError as error:\n"
        "    print(type(error).__name__, error.name, error)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.startswith("ImportError hypothesis ")
    assert "pip install 'sas[test]'" in done.stdout and "'test' extra" in done.stdout
