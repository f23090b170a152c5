"""The ``tactree`` command line: validate, render, run, bench, bench-merge, view, replay, blame, plot, skills, teach.

Exit codes: 0 success (a valid spec, a tree that ended in SUCCESS), 1 a tree
that ended in FAILURE, 2 a user error (invalid spec, missing file, unknown
backend), printed as ``FILE:LINE:COL: error: …`` lines on stderr with no
traceback. Set ``TACTREE_DEBUG=1`` to see tracebacks of internal errors.
"""

from __future__ import annotations

import os
import sys

from tactree.cli import logs, ros, runs, specs, teach
from tactree.cli.common import EXIT_INTERNAL, app

__all__ = ["app", "main", "logs", "ros", "runs", "specs", "teach"]


def main() -> None:
    """Console entry point: no traceback for anything short of a bug (exit 3)."""
    try:
        app()
    except SystemExit:
        raise
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except Exception as exc:
        if os.environ.get("TACTREE_DEBUG"):
            raise
        print(f"internal error: {type(exc).__name__}: {exc} (set TACTREE_DEBUG=1 for a traceback)", file=sys.stderr)
        sys.exit(EXIT_INTERNAL)
