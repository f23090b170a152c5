"""Start ``tactree serve`` as a subprocess on a ROS 2 domain of its own and wait until it serves (tests, benchmarks,
scripts that need a simulated cell on ROS 2). Needs no rclpy in the calling process."""

from __future__ import annotations

import os
import queue
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from tactree.errors import BackendError
from tactree.ros2.names import READY

__all__ = ["BridgeProcess", "start_bridge", "ros_env", "READY_TIMEOUT"]

READY_TIMEOUT = 120.0
"""Longest wait [s] for a bridge to build its cell and say it is ready."""


def ros_env(domain: int) -> dict[str, str]:
    """This process's environment on ROS 2 domain ``domain``, discovery kept on this machine."""
    return {**os.environ, "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}


@dataclass
class BridgeProcess:
    """A running ``tactree serve``."""

    process: subprocess.Popen[str]
    domain: int
    output: list[str]

    def stop(self) -> None:
        """Ask it to stop (SIGTERM), and kill it if it does not within 10 s."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def start_bridge(cell: Path, domain: int, *args: str, timeout: float = READY_TIMEOUT) -> BridgeProcess:
    """Start ``tactree serve CELL ARGS`` on ``domain`` and return once it printed its ready line."""
    exe = str(Path(sys.executable).with_name("tactree"))
    proc = subprocess.Popen([exe, "serve", str(cell), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=ros_env(domain))
    lines: queue.Queue[str] = queue.Queue()
    bridge = BridgeProcess(proc, domain, [])

    def pump() -> None:
        for line in proc.stdout:  # type: ignore[union-attr]
            bridge.output.append(line)
            lines.put(line)

    threading.Thread(target=pump, daemon=True).start()
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            line = lines.get(timeout=0.5)
        except queue.Empty:
            if proc.poll() is not None:
                break
            continue
        if line.startswith(READY):
            return bridge
    bridge.stop()
    raise BackendError(f"`tactree serve {cell}` did not get ready: {''.join(bridge.output)[-2000:]}")
