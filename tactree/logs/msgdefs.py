"""Message definitions of the run log: ROS 2 types for sensors, JSON schemas for the tree.

Sensor streams are written with the standard ROS 2 message types where one
exists (so a log opens in Foxglove and converts for ``ros2 bag``), and with
types of our own (package ``tactree_msgs``) for what ROS has no type for:
taxel arrays with their contact indicator, HMM state posteriors and gains.
Each definition is written the way MCAP's ``ros2msg`` schema encoding wants
it: the type's own fields, then every type it uses after a ``MSG:`` line.
Tree events (structure, statuses, guards, blackboard, result) are JSON
messages with a JSON Schema each.
"""

from __future__ import annotations

import json

__all__ = ["ROS2_TYPES", "ros2_schema", "JSON_TOPICS", "json_schema"]

_SEPARATOR = "=" * 80

_BASE: dict[str, str] = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "geometry_msgs/Vector3": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Point": "float64 x\nfloat64 y\nfloat64 z",
    "geometry_msgs/Quaternion": "float64 x\nfloat64 y\nfloat64 z\nfloat64 w",
    "geometry_msgs/Pose": "Point position\nQuaternion orientation",
    "geometry_msgs/Wrench": "Vector3 force\nVector3 torque",
    "sensor_msgs/PointField": (
        "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\n"
        "uint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count"
    ),
}

_TOP: dict[str, tuple[str, tuple[str, ...]]] = {
    "geometry_msgs/WrenchStamped": (
        "std_msgs/Header header\nWrench wrench",
        ("std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Wrench", "geometry_msgs/Vector3"),
    ),
    "geometry_msgs/PoseStamped": (
        "std_msgs/Header header\nPose pose",
        ("std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"),
    ),
    "sensor_msgs/JointState": (
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "sensor_msgs/Range": (
        "std_msgs/Header header\nuint8 ULTRASOUND=0\nuint8 INFRARED=1\nuint8 radiation_type\n"
        "float32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "sensor_msgs/PointCloud2": (
        "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
        "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense",
        ("std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/PointField"),
    ),
    "tactree_msgs/TactileArray": (
        "# Taxel voltages of a sensorized finger, row-major, and the contact indicator of Eq. 3.1-3.2.\n"
        "std_msgs/Header header\nuint32 rows\nuint32 cols\nfloat64 pitch\nfloat64[] voltages\nfloat64 indicator",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "tactree_msgs/HmmPosterior": (
        "# Posterior probability of each hidden state of an HMM, and the most likely one.\n"
        "std_msgs/Header header\nstring model\nstring[] states\nfloat64[] probabilities\nuint32 most_likely",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "tactree_msgs/GraspLoop": (
        "# One tick of a shared-autonomy grasp (thesis Fig. 5.1): the grip strength fed back and its band, the\n"
        "# operator's intent before and after the deadband (Eq. 5.11-5.12), the two motors' duty cycles, each\n"
        "# sensorized finger's gain (Eq. 5.3) and risk of instability (Sec. 5.5.5; NaN where undefined), sEMG dropouts.\n"
        "std_msgs/Header header\nfloat64 target\nfloat64 tolerance\nfloat64 strength\nfloat64 sigma\nfloat64 sigma_db\n"
        "float64 duty_under\nfloat64 duty_over\nstring[] fingers\nfloat64[] gains\nfloat64[] risk\nuint32 dropouts",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "tactree_msgs/ProgrammingTick": (
        "# One tick of a human-in-the-loop programming session (thesis Fig. 4.5, 4.7-4.10): the FSM state (1-4), the\n"
        "# other forearm's co-contraction gamma (0-100), the discrete decoder's gesture, the continuous decoder's sigma\n"
        "# (NaN outside State 3), the vibration motor's intensity and the picking option shown.\n"
        "std_msgs/Header header\nuint8 state\nfloat64 gamma\nstring gesture\nfloat64 sigma\nfloat64 vibration\nuint32 selection",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
    "tactree_msgs/Gain": (
        "# A scalar gain of a controller (e.g. the HMM-modulated shared-autonomy gain).\n"
        "std_msgs/Header header\nstring name\nfloat64 gain",
        ("std_msgs/Header", "builtin_interfaces/Time"),
    ),
}

ROS2_TYPES: tuple[str, ...] = tuple(_TOP)
"""The ROS 2 message types the run log writes."""


def ros2_schema(datatype: str) -> str:
    """The ``ros2msg`` schema text of ``datatype``: its fields, then each type it depends on."""
    text, deps = _TOP[datatype]
    parts = [text]
    for dep in deps:
        parts.append(f"{_SEPARATOR}\nMSG: {dep}\n{_BASE[dep]}")
    return "\n".join(parts) + "\n"


_ROW = {"type": "array"}
JSON_TOPICS: dict[str, tuple[str, dict[str, object]]] = {
    "/tactree/tree": (
        "tactree.Tree",
        {
            "type": "object",
            "description": "The tree once, at the start: its nodes (ids n0, n1, … in depth-first order) and its Graphviz layout source.",
            "properties": {"spec": {"type": "string"}, "name": {"type": "string"}, "nodes": {"type": "array"}, "dot": {"type": "string"}},
            "required": ["nodes", "dot"],
        },
    ),
    "/tactree/tick": (
        "tactree.Tick",
        {
            "type": "object",
            "description": "One tick: simulation time t [s], wall time [s since the epoch], and the nodes whose status or feedback changed as [id, status, feedback].",
            "properties": {"tick": {"type": "integer"}, "t": {"type": "number"}, "wall": {"type": "number"}, "status": _ROW},
            "required": ["tick", "t", "wall", "status"],
        },
    ),
    "/tactree/guards": (
        "tactree.Guards",
        {
            "type": "object",
            "description": "The guard evaluations of one tick as [node id, phase:guard, ok, value, threshold, message].",
            "properties": {"tick": {"type": "integer"}, "t": {"type": "number"}, "evals": _ROW},
            "required": ["tick", "t", "evals"],
        },
    ),
    "/tactree/blackboard": (
        "tactree.Blackboard",
        {
            "type": "object",
            "description": "Blackboard writes of one tick as [key, value].",
            "properties": {"tick": {"type": "integer"}, "t": {"type": "number"}, "writes": _ROW},
            "required": ["tick", "t", "writes"],
        },
    ),
    "/tactree/result": (
        "tactree.Result",
        {"type": "object", "description": "The run's outcome: status, times, ticks, failure (blame), stopped_by, commands left after the halt, seed."},
    ),
}
"""JSON topics of the run log: topic → (schema name, JSON Schema)."""


def json_schema(topic: str) -> tuple[str, bytes]:
    """The schema name and encoded JSON Schema of a JSON topic."""
    name, schema = JSON_TOPICS[topic]
    return name, json.dumps(schema).encode()
