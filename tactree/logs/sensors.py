"""The backend's sensor streams as ROS 2 messages, and the scalar signals in them.

:class:`SensorSampler` reads every sensor a backend offers — wrist F/T and
tool pose of each arm, finger joints, taxels and fingertip proximity of each
gripper, the fingertip forces or taxel pads of each hand, point clouds of each
camera — at a fixed rate of run time and turns each reading into a ROS 2
message (a plain dict that the CDR encoder takes). The estimates skills report
to the run's memory (a grasp loop's intent and gains, phase
posteriors: :meth:`~tactree.run_memory.RunMemory.report`) are
sampled with them.
:func:`scalars` flattens a message, written or read back, into the named
scalar signals that plots, the viewer and blame use (``/left/wrench.force.norm``),
so a live run and its replay show the same signals under the same names.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactree.backend import TAXEL_PITCH, Backend
from tactree.perception.contact_state import observe_contact
from tactree.pointcloud import cloud_fields
from tactree.run_memory import memory_for
from tactree.topics import cloud_topic, finger_topic, fingertip_topic, pose_topic, proximity_topic, tactile_topic, wrench_topic

__all__ = [
    "Sample",
    "SensorSampler",
    "scalars",
    "PROXIMITY_RANGE",
]

PROXIMITY_RANGE = (0.0, 0.100)
"""Range of the fingertip time-of-flight sensor [m] (VL6180X, §3.3.2)."""


@dataclass(frozen=True)
class Sample:
    """One sensor reading as a ROS 2 message of type ``datatype`` on ``topic``."""

    topic: str
    datatype: str
    message: dict[str, Any]


def _stamp(t: float) -> dict[str, int]:
    sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)  # the same rounding as the log's log_time
    return {"sec": sec, "nanosec": nanosec}


def _header(stamp: dict[str, int], frame: str) -> dict[str, Any]:
    return {"stamp": stamp, "frame_id": frame}


def _quaternion(rpy: tuple[float, float, float]) -> dict[str, float]:
    r, p, y = (a / 2 for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return {
        "x": sr * cp * cy - cr * sp * sy,
        "y": cr * sp * cy + sr * cp * sy,
        "z": cr * cp * sy - sr * sp * cy,
        "w": cr * cp * cy + sr * sp * sy,
    }


def _xyz(v: tuple[float, float, float]) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


class SensorSampler:
    """Reads a backend's sensors every ``period`` [s] of run time (point clouds every ``cloud_period``).

    The tactile frame and its ‖I_c‖ come from the run's perception state
    (:func:`~tactree.perception.contact_state.observe_contact`): the logged indicator is the
    one the guards see, and logging it changes nothing they see.
    """

    def __init__(self, backend: Backend, period: float = 0.02, cloud_period: float = 1.0) -> None:
        self.backend = backend
        self._memory = memory_for(backend)
        self.period = period
        self.cloud_period = cloud_period
        self._next = -math.inf
        self._next_cloud = -math.inf

    def sample(self, t: float) -> list[Sample]:
        """The readings due at run time ``t`` (empty between sampling instants)."""
        out: list[Sample] = []
        if t + 1e-9 >= self._next:
            self._next = t + self.period
            out.extend(self._fast(t))
        if self.backend.cameras and t + 1e-9 >= self._next_cloud:
            self._next_cloud = t + self.cloud_period
            out.extend(Sample(cloud_topic(name), "sensor_msgs/PointCloud2", _cloud(cam.point_cloud(), t))
                       for name, cam in self.backend.cameras.items() if not cam.on_demand)
        return out

    def _fast(self, t: float) -> Iterator[Sample]:
        stamp = _stamp(t)  # one stamp shared by the tick's messages
        for name, arm in self.backend.arms.items():
            wrench, pose = arm.wrench(), arm.pose()
            yield Sample(wrench_topic(name), "geometry_msgs/WrenchStamped",
                         {"header": _header(stamp, "world"), "wrench": {"force": _xyz(wrench.force), "torque": _xyz(wrench.torque)}})
            yield Sample(pose_topic(name), "geometry_msgs/PoseStamped",
                         {"header": _header(stamp, "world"), "pose": {"position": _xyz(pose.p_world), "orientation": _quaternion(pose.rpy_world)}})
        for name, gripper in self.backend.grippers.items():
            half = gripper.width() / 2
            yield Sample(finger_topic(name), "sensor_msgs/JointState",
                         {"header": _header(stamp, name), "name": [f"{name}_finger_left", f"{name}_finger_right"],
                          "position": [half, half], "velocity": [], "effort": []})
            frame, indicator = observe_contact(self._memory, name)
            taxels = np.asarray(frame, dtype=np.float32).astype(float)  # float32 on the wire: live = replay
            yield Sample(tactile_topic(name), "tactree_msgs/TactileArray",
                         {"header": _header(stamp, f"{name}_finger"), "rows": taxels.shape[0], "cols": taxels.shape[1], "pitch": TAXEL_PITCH,
                          "voltages": taxels.ravel().tolist(), "indicator": indicator})
            distance = gripper.proximity()
            yield Sample(proximity_topic(name), "sensor_msgs/Range",
                         {"header": _header(stamp, f"{name}_fingertip"), "radiation_type": 1, "field_of_view": 0.44,
                          "min_range": PROXIMITY_RANGE[0], "max_range": PROXIMITY_RANGE[1],
                          "range": math.inf if distance is None else float(np.float32(distance))})
        for name, hand in self.backend.hands.items():
            readings = np.asarray(hand.tactile(), dtype=float)
            for finger, reading in zip(hand.fingers, readings, strict=True):
                frame = f"{name}_{finger}_tip"
                if hand.taxel_pitch is None:
                    yield Sample(fingertip_topic(name, finger), "geometry_msgs/WrenchStamped",
                                 {"header": _header(stamp, frame), "wrench": {"force": _xyz(tuple(reading)), "torque": _xyz((0.0, 0.0, 0.0))}})
                else:
                    side = int(round(math.sqrt(reading.size)))
                    volts = reading.astype(np.float32).astype(float)
                    yield Sample(fingertip_topic(name, finger), "tactree_msgs/TactileArray",
                                 {"header": _header(stamp, frame), "rows": side, "cols": side, "pitch": hand.taxel_pitch,
                                  "voltages": volts.tolist(), "indicator": math.nan})
        for topic, datatype, frame, fields in self._memory.take_reports():
            yield Sample(topic, datatype, {"header": _header(stamp, frame), **fields})


def _cloud(points: np.ndarray, t: float) -> dict[str, Any]:
    return {"header": _header(_stamp(t), "world"), **cloud_fields(points)}


def _get(msg: Any, name: str) -> Any:
    return msg[name] if isinstance(msg, dict) else getattr(msg, name)


def _vec(prefix: str, v: Any) -> dict[str, float]:
    return {f"{prefix}.{axis}": float(_get(v, axis)) for axis in "xyz"}


def _wrench(msg: Any) -> dict[str, float]:
    w = _get(msg, "wrench")
    out = {**_vec("force", _get(w, "force")), **_vec("torque", _get(w, "torque"))}
    out["force.norm"] = math.sqrt(out["force.x"] ** 2 + out["force.y"] ** 2 + out["force.z"] ** 2)
    return out


def _range(msg: Any) -> dict[str, float]:
    value = float(_get(msg, "range"))
    return {"range": value if math.isfinite(value) else math.nan}


def _grasp_loop(msg: Any) -> dict[str, float]:
    out = {k: float(_get(msg, k)) for k in ("target", "tolerance", "strength", "sigma", "sigma_db", "duty_under", "duty_over", "dropouts")}
    for finger, gain, risk in zip(_get(msg, "fingers"), _get(msg, "gains"), _get(msg, "risk"), strict=True):
        out[f"gain.{finger}"] = float(gain)
        out[f"risk.{finger}"] = float(risk)
    return out


def _posterior(msg: Any) -> dict[str, float]:
    out = {f"p.{s}": float(p) for s, p in zip(_get(msg, "states"), _get(msg, "probabilities"), strict=True)}
    out["most_likely"] = float(_get(msg, "most_likely"))
    return out


_FLATTEN: dict[str, Callable[[Any], dict[str, float]]] = {
    "geometry_msgs/WrenchStamped": _wrench,
    "geometry_msgs/PoseStamped": lambda m: _vec("position", _get(_get(m, "pose"), "position")),
    "sensor_msgs/JointState": lambda m: {f"position.{n}": float(p) for n, p in zip(_get(m, "name"), _get(m, "position"), strict=False)},
    "sensor_msgs/Range": _range,
    "tactree_msgs/TactileArray": lambda m: {"indicator": float(_get(m, "indicator")), "voltage_max": float(max(_get(m, "voltages"), default=0.0))},
    "tactree_msgs/HmmPosterior": _posterior,
    "tactree_msgs/Gain": lambda m: {"gain": float(_get(m, "gain"))},
    "tactree_msgs/GraspLoop": _grasp_loop,
    "tactree_msgs/ProgrammingTick": lambda m: {k: float(_get(m, k)) for k in ("state", "gamma", "sigma", "vibration", "selection")},
}


def scalars(topic: str, datatype: str, message: Any) -> dict[str, float]:
    """The message's scalar signals, named ``TOPIC.FIELD`` (nothing for point clouds)."""
    flatten = _FLATTEN.get(datatype)
    if flatten is None:
        return {}
    return {f"{topic}.{field}": value for field, value in flatten(message).items()}
