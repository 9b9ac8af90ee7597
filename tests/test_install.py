"""The installed dependencies work together: importing the simulator prints nothing (libsumo
warns on stdout when pyarrow is not the version its bundled libarrow comes from, and any text on
stdout breaks ``--json`` output)."""

from __future__ import annotations

import subprocess
import sys


def test_importing_libsumo_and_pyarrow_prints_nothing() -> None:
    done = subprocess.run(
        [sys.executable, "-c", "import pyarrow, libsumo"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""
