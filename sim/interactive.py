"""MuJoCo's interactive viewer on a simulated run (``tactree run --viewer``), when a display exists."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from tactree.errors import BackendError

if TYPE_CHECKING:
    from tactree.sim.backend import SimBackend

__all__ = ["open_viewer"]


class _ViewerSync:
    """Step observer that shows the latest physics state in the passive viewer."""

    def __init__(self, handle: object) -> None:
        self.handle = handle

    def __call__(self, backend: SimBackend) -> None:
        if self.handle.is_running():  # type: ignore[attr-defined]
            self.handle.sync()  # type: ignore[attr-defined]

    def close(self) -> None:
        self.handle.close()  # type: ignore[attr-defined]


def open_viewer(backend: SimBackend) -> None:
    """Open the passive viewer on ``backend``'s model; a clear error where there is no display."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise BackendError("--viewer needs a display (DISPLAY is not set); use --video FILE.mp4 to record the run headless")
    import mujoco.viewer

    try:
        handle = mujoco.viewer.launch_passive(backend.model, backend.data)
    except Exception as exc:  # no GL on this display
        raise BackendError(f"--viewer: cannot open MuJoCo's viewer: {exc}") from exc
    backend.add_step_observer(_ViewerSync(handle))
