"""Signals → meaning: tactile indicators, grip and wrist forces, guards built on them."""

from __future__ import annotations

from tactree.registry import Registry

__all__ = ["register"]


def register(registry: Registry) -> None:
    """Add the built-in conditions to ``registry``."""
    from tactree.perception.conditions import CONDITIONS

    for info in CONDITIONS:
        registry.add(info, origin="tactree.perception")
