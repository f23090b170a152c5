"""The worker threads planners compute in, and how simulated runs stay deterministic.

Planner nodes never block a tick: they submit their computation here and
poll it. In simulation the runner calls :func:`drain` before stepping the
physics, so a computation takes no simulated time and its result is seen on
the tick after it was started, whatever the machine's load. On a real cell
(wall clock) nothing waits and results arrive when they are ready.
"""

from __future__ import annotations

import concurrent.futures
import threading
from collections.abc import Callable
from typing import Any

__all__ = ["submit", "drain"]

_lock = threading.Lock()
_pool: concurrent.futures.ThreadPoolExecutor | None = None
_pending: set[concurrent.futures.Future[Any]] = set()


def submit(fn: Callable[..., Any], *args: Any) -> concurrent.futures.Future[Any]:
    """Run ``fn(*args)`` in a worker thread."""
    global _pool
    with _lock:
        if _pool is None:
            _pool = concurrent.futures.ThreadPoolExecutor(max_workers=2, thread_name_prefix="tactree-planner")
        future = _pool.submit(fn, *args)
        _pending.add(future)
    future.add_done_callback(_forget)
    return future


def _forget(future: concurrent.futures.Future[Any]) -> None:
    with _lock:
        _pending.discard(future)


def drain(timeout: float | None = None) -> None:
    """Wait until every submitted computation has finished (or ``timeout`` [s] passes)."""
    with _lock:
        waiting = list(_pending)
    if waiting:
        concurrent.futures.wait(waiting, timeout=timeout)
