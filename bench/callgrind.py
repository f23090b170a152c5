"""Counting a Python process's CPU instructions under valgrind's callgrind.

Wall time on a shared machine moves by ±10 % between invocations; the
instruction count of the same process on the same inputs does not, so the
benchmarks use it for noise-free ratios.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

__all__ = ["instructions"]


def instructions(script: str, *args: str) -> int:
    """Instructions executed by ``python script args…`` from start to exit."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, script, *args]
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise RuntimeError(proc.stderr[-2000:])
        for line in out.read_text().splitlines():
            if line.startswith(("summary:", "totals:")):
                return int(line.split()[1])
    raise RuntimeError("callgrind wrote no totals")
