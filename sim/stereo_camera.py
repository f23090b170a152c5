"""The simulated stereo pair near the gripper (thesis §4.2.2): both cameras rendered by MuJoCo where the cell's rig
puts them (:mod:`tactree.stereo_rig`), with Gaussian sensor noise, captured when a node asks."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from tactree.cell import StereoSpec
from tactree.sim.devices import sized_renderer
from tactree.sim.scene import stereo_camera_names
from tactree.stereo_rig import PinholeCamera, stereo_cameras

__all__ = ["SimStereoPair"]


class SimStereoPair:
    """The backend's ``stereo[arm]`` in simulation."""

    def __init__(self, spec: StereoSpec, model: mujoco.MjModel, data: mujoco.MjData, noise: Callable[[str], np.random.Generator]) -> None:
        self.arm = spec.arm
        self.cameras: tuple[PinholeCamera, PinholeCamera] = stereo_cameras(spec)
        self._spec, self._model, self._data, self._noise = spec, model, data, noise
        self._ids = tuple(model.camera(n).id for n in stereo_camera_names(spec.arm))
        self._renderer: mujoco.Renderer | None = None
        self._options = mujoco.MjvOption()
        self._options.sitegroup[:] = 0  # sites are markers for people, not things a camera sees

    def capture(self) -> tuple[np.ndarray, np.ndarray]:
        if self._renderer is None:
            self._renderer = sized_renderer(self._model, self._spec.height, self._spec.width)
        rng = self._noise(f"stereo:{self.arm}")
        images = []
        for cam in self._ids:
            self._renderer.update_scene(self._data, camera=cam, scene_option=self._options)
            image = self._renderer.render().astype(float)
            if self._spec.noise > 0:
                image += rng.normal(0.0, self._spec.noise, image.shape)
            images.append(np.clip(np.rint(image), 0, 255).astype(np.uint8))
        return images[0], images[1]

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
