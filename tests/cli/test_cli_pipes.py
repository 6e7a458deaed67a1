"""The command line when its reader goes away: ``twofold info head | head -1`` ends quietly."""

from __future__ import annotations

import subprocess
import sys


def test_a_closed_pipe_is_not_an_error() -> None:
    p = subprocess.Popen([sys.executable, "-m", "twofold.cli", "info", "head"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    assert p.stdout is not None and p.stderr is not None
    p.stdout.close()  # the reader is gone before the first line is written
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 0
    assert "error" not in err.lower() and "Traceback" not in err
