"""Headless video of a simulated run: frames rendered offscreen (EGL) at a fixed rate of run time, written as MP4."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import mujoco

from tactree.errors import BackendError

if TYPE_CHECKING:
    from tactree.sim.backend import SimBackend

__all__ = ["VideoRecorder"]

_COSTLY = (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION)


class VideoRecorder:
    """Step observer of a :class:`~tactree.sim.backend.SimBackend` writing ``path`` from ``camera`` at ``fps``."""

    def __init__(self, model: mujoco.MjModel, path: Path, camera: str, fps: int = 20, width: int = 640, height: int = 480) -> None:
        import imageio.v2 as imageio

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._writer = imageio.get_writer(str(self.path), fps=fps, codec="libx264", quality=7, macro_block_size=8)
        except Exception as exc:  # no ffmpeg, an unwritable path
            raise BackendError(f"{self.path}: cannot write the video: {exc}") from exc
        self._renderer = mujoco.Renderer(model, height, width)
        self._camera = camera
        self._period = 1.0 / fps
        self._next = 0.0
        self.frames = 0

    def __call__(self, backend: SimBackend) -> None:
        if backend.clock.now() + 1e-9 < self._next:
            return
        self._renderer.update_scene(backend.data, camera=self._camera)
        for flag in _COSTLY:  # software GL (Mesa llvmpipe) spends two thirds of a frame on these
            self._renderer.scene.flags[flag] = 0
        self._writer.append_data(self._renderer.render())
        self.frames += 1
        self._next += self._period

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
            self._renderer.close()
