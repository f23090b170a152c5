"""What really happened in the simulated cell, for tests and datasets only: skills never see it.

Skills learn about the world through sensors alone (§3.3.1); these queries
read MuJoCo's state directly so tests can check that a sensor told the truth
(a connector really locked, a wire really sits in its clip).
"""

from __future__ import annotations

import mujoco
import numpy as np

from tactree.sim.scene import CellScene
from tactree.sim.wires import chain_points

__all__ = ["GroundTruth", "LOCK_TOLERANCE"]

LOCK_TOLERANCE = 1e-3
"""A connector whose centre is within this of its holder's locked position, along the axis, is locked [m]."""
LATERAL_TOLERANCE = 3e-3
"""…and within this across it [m]."""


class GroundTruth:
    def __init__(self, scene: CellScene, data: mujoco.MjData) -> None:
        self.scene, self.model, self.data = scene, scene.model, data
        self._connector = {b: scene.model.body(n).id for b, n in scene.connectors.items()}
        self._wires = {w.name: (w, np.array([scene.model.body(b).id for b in w.bodies])) for w in scene.wires}

    def connector_pose(self, branch: str) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and rotation matrix of ``branch``'s connector centre."""
        body = self._connector[branch]
        return self.data.xpos[body].copy(), self.data.xmat[body].reshape(3, 3).copy()

    def connector_in_tool(self, branch: str, arm: str) -> tuple[np.ndarray, np.ndarray]:
        """Position [m] and rotation matrix of ``branch``'s connector centre in ``arm``'s tool frame (origin the tool
        centre point, the flange's axes: the frame the stereo pair's estimate is in)."""
        tcp = self.model.site(f"{arm}/tcp").id
        rotation, origin = self.data.site_xmat[tcp].reshape(3, 3), self.data.site_xpos[tcp]
        position, frame = self.connector_pose(branch)
        return rotation.T @ (position - origin), rotation.T @ frame

    def connector_locked(self, branch: str) -> bool:
        """Whether ``branch``'s connector sits in its holder below the snap-fit tabs."""
        holder = self.scene.cell.holder_for(branch)
        name = next(n for n, h in self.scene.cell.holders.items() if h is holder)
        pos, rot = self.scene.holder_frames[name]
        local = rot.T @ (self.connector_pose(branch)[0] - pos)
        return bool(abs(local[2]) <= LOCK_TOLERANCE and np.linalg.norm(local[:2]) <= LATERAL_TOLERANCE)

    def wire_points(self, wire: str) -> np.ndarray:
        """Centreline points of ``wire`` in the world, shape (n + 1, 3) [m]."""
        chain, ids = self._wires[wire]
        return chain_points(self.data, ids, np.asarray(chain.segment_lengths), per_segment=8)

    def audit(self) -> dict[str, dict[str, object]]:
        """What a benchmark checks after a run: which connectors are locked, which wires each clip retains, and
        each branch's wires (so a clip holding only some of them can be told) and the clips on each branch's route
        as the cell file names them."""
        wires: dict[str, list[str]] = {}
        for chain, _ in self._wires.values():
            wires.setdefault(chain.branch, []).append(chain.name)
        return {"connectors_locked": {b: self.connector_locked(b) for b in sorted(self._connector)},
                "clips": {c: self.wires_in_clip(c) for c in sorted(self.scene.clip_frames)},
                "wires": {b: sorted(names) for b, names in sorted(wires.items())},
                "routes": {b: sorted(c for c, clip in self.scene.cell.clips.items() if clip.branch == b) for b in sorted(wires)}}

    def wires_in_clip(self, clip: str) -> list[str]:
        """Names of the wires with a centreline point retained by ``clip``."""
        pos, rot = self.scene.clip_frames[clip]
        inside = []
        for name in self._wires:
            local = (self.wire_points(name) - pos) @ rot
            if np.any(self.scene.clip_geometry.retained(local)):
                inside.append(name)
        return inside
