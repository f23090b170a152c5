"""What every world backend keeps of the commands it started, so halting can stop them all."""

from __future__ import annotations

import abc
from collections.abc import Iterable
from typing import Protocol

from tactree.backend import Command

__all__ = ["CommandLedger"]


class _Stoppable(Protocol):
    def stop(self) -> None: ...


class CommandLedger(abc.ABC):
    """Mixin for a backend: ``_issued`` commands, ``active_commands`` and ``stop_all`` over :meth:`_devices`."""

    _issued: list[Command]

    @abc.abstractmethod
    def _devices(self) -> Iterable[_Stoppable]:
        """Every device that can be moving: arms, grippers, tools."""

    def active_commands(self) -> list[Command]:
        self._issued = [c for c in self._issued if not c.done]
        return list(self._issued)

    def stop_all(self) -> None:
        for device in self._devices():
            device.stop()
        for cmd in self._issued:
            cmd.cancel()
