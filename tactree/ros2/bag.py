"""A rosbag2 of a ``ros2`` run: every message the backend received, as the CDR bytes that came over DDS.

Written with ``rosbags`` (bag format version 9, MCAP storage: what ROS 2 Jazzy's ``ros2 bag`` writes by default), so
``ros2 bag info`` and ``ros2 bag play`` on a ROS 2 machine read it; the types tactree defines (``tactree_msgs``,
and the parts of ``control_msgs`` it builds) are registered from ``ros2/``'s message files so that each connection
carries its full definition and RIHS01 type hash. Messages are stamped with the cell's time (a header's stamp, or the
clock's), as ``ros2 bag record`` does with ``use_sim_time``.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tactree.errors import BackendError

__all__ = ["BagWriter", "interface_dirs"]


def interface_dirs() -> list[Path]:
    """The installed share folders of the interface packages tactree builds into its environment (``ros2/*/``)."""
    return [d for d in (Path(sys.prefix) / "share" / p for p in ("control_msgs", "tactree_msgs")) if (d / "msg").is_dir()]


def _typestore() -> Any:
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for share in interface_dirs():
        for msg in sorted((share / "msg").glob("*.msg")):
            types.update(get_types_from_msg(msg.read_text(encoding="utf-8"), f"{share.name}/msg/{msg.stem}"))
    store.register(types)
    return store


class BagWriter:
    """Writes the messages of one run into the rosbag2 directory ``path`` (which must not exist yet)."""

    def __init__(self, path: Path) -> None:
        if path.exists():
            raise BackendError(f"--bag {path}: already exists (rosbag2 writes a new directory)")
        self.path = path
        self._store = _typestore()
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections: dict[str, Any] = {}
        self.messages = 0

    def write(self, topic: str, msgtype: str, stamp_ns: int, data: bytes) -> None:
        """Add one message (``msgtype`` as ``pkg/msg/Name``) with its serialized bytes."""
        conn = self._connections.get(topic)
        if conn is None:
            conn = self._writer.add_connection(topic, msgtype, typestore=self._store)
            self._connections[topic] = conn
        self._writer.write(conn, stamp_ns, data)
        self.messages += 1

    def close(self) -> None:
        self._writer.close()
