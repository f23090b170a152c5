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
VIDEO_SUFFIXES = (".mp4", ".mkv", ".mov", ".avi")


class VideoRecorder:
    """Step observer of a :class:`~tactree.sim.backend.SimBackend` writing ``path`` from ``camera`` at ``fps``."""

    def __init__(self, model: mujoco.MjModel, path: Path, camera: str, fps: int = 20, width: int = 640, height: int = 480) -> None:
        import imageio.v2 as imageio

        self.path = Path(path)
        if self.path.suffix.lower() not in VIDEO_SUFFIXES:
            raise BackendError(f"{self.path}: a video file must end in {', '.join(VIDEO_SUFFIXES)}")
        self._writer = None
        self._renderer = None
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._renderer = mujoco.Renderer(model, height, width)
            self._writer = imageio.get_writer(str(self.path), fps=fps, codec="libx264", quality=7, macro_block_size=8)
        except Exception as exc:  # no GL, no ffmpeg, an unwritable path
            self.close()
            raise BackendError(f"{self.path}: cannot record the video: {exc}") from exc
        self._camera = camera
        self._period = 1.0 / fps
        self._next = 0.0
        self.frames = 0

    def __call__(self, backend: SimBackend) -> None:
        if backend.clock.now() + 1e-9 < self._next:
            return
        self._renderer.update_scene(backend.data, camera=self._camera)  # type: ignore[union-attr]
        for flag in _COSTLY:  # software GL (Mesa llvmpipe) spends two thirds of a frame on these
            self._renderer.scene.flags[flag] = 0  # type: ignore[union-attr]
        image = self._renderer.render()  # type: ignore[union-attr]
        try:
            while backend.clock.now() + 1e-9 >= self._next:  # ticks longer than a frame repeat it, so time stays true
                self._writer.append_data(image)  # type: ignore[union-attr]
                self.frames += 1
                self._next += self._period
        except Exception as exc:  # the disk filled up, ffmpeg died
            raise BackendError(f"{self.path}: writing the video failed: {exc}") from exc

    def close(self) -> None:
        if self._writer is not None:
            writer, self._writer = self._writer, None
            try:
                writer.close()
            except Exception:  # noqa: BLE001 - a broken writer is already reported; closing must not raise again
                pass
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
