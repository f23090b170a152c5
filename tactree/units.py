"""Physical quantities in specs, converted to SI once, at load time.

A spec may write ``20s``, ``500ms``, ``15N``, ``10deg``, ``5mm`` or ``10mm/s``;
a bare number is read in the field's *bare unit* (seconds for durations,
newtons for forces, metres for lengths unless a field says otherwise, and
degrees for angles, as the thesis's sequence files write them, Fig. 3.14).
Params models declare their quantities with the ``Annotated`` aliases below,
so conversion, validation errors and the ``tactree skills`` listing all come
from one declaration.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, Field

__all__ = [
    "si_values",
    "UNITS",
    "parse_quantity",
    "quantity",
    "Duration",
    "Force",
    "Length",
    "LengthMM",
    "Velocity",
    "AngleDeg",
    "ComplianceMM",
]

UNITS: dict[str, tuple[str, dict[str, float]]] = {
    "duration": ("s", {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}),
    "force": ("N", {"N": 1.0, "mN": 1e-3, "kN": 1e3}),
    "length": ("m", {"m": 1.0, "cm": 1e-2, "mm": 1e-3}),
    "velocity": ("m/s", {"m/s": 1.0, "mm/s": 1e-3, "cm/s": 1e-2}),
    "angle": ("rad", {"rad": 1.0, "deg": math.pi / 180.0}),
    "compliance": ("m/N", {"m/N": 1.0, "mm/N": 1e-3}),
}
"""Per quantity kind: the SI unit and the factor of every accepted unit to it."""

_NUMBER_UNIT = re.compile(r"^\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*([A-Za-z/]*)\s*$")


def parse_quantity(value: Any, kind: str, bare: str | None = None) -> float:
    """Convert ``value`` (a number or a ``"<number><unit>"`` string) to SI.

    Raises ``ValueError`` with a message naming the accepted units.
    """
    si, factors = UNITS[kind]
    bare_unit = bare or si
    accepted = ", ".join(factors)
    a_kind = ("an " if kind[0] in "aeiou" else "a ") + kind
    if isinstance(value, bool):
        raise ValueError(f"expected {a_kind}, got a boolean")
    if isinstance(value, int):
        if abs(value) > 10**300:
            raise ValueError(f"{kind} {str(value)[:12]}… is too large")
        number, unit = float(value), bare_unit
    elif isinstance(value, float):
        number, unit = value, bare_unit
    elif isinstance(value, str):
        match = _NUMBER_UNIT.match(value)
        if match is None:
            raise ValueError(f"expected {a_kind} such as `1.5{si}` (units: {accepted}), got `{value}`")
        number, unit = float(match.group(1)), match.group(2) or bare_unit
    else:
        raise ValueError(f"expected {a_kind} (units: {accepted})")
    if unit not in factors:
        raise ValueError(f"unknown {kind} unit `{unit}`; use one of {accepted}")
    if not math.isfinite(number):
        raise ValueError(f"{kind} must be finite")
    return number * factors[unit]


def quantity(kind: str, bare: str | None = None) -> Any:
    """An ``Annotated[float, ...]`` type that parses ``kind`` values into SI."""
    si, _ = UNITS[kind]
    extra = {"unit": si, "bare_unit": bare or si, "quantity": kind}
    return Annotated[
        float,
        BeforeValidator(lambda v: parse_quantity(v, kind, bare)),
        Field(json_schema_extra=extra),
    ]


Duration = quantity("duration")
Force = quantity("force")
Length = quantity("length")
LengthMM = quantity("length", bare="mm")
Velocity = quantity("velocity")
AngleDeg = quantity("angle", bare="deg")
ComplianceMM = quantity("compliance", bare="mm/N")


def si_values(model: BaseModel) -> dict[str, Any]:
    """``model``'s field values as plain data that validates back to the same model: each quantity written with its SI
    unit (``"0.002m"``, never a bare number, which a field may read in another unit), nested models likewise."""
    out: dict[str, Any] = {}
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        if isinstance(value, BaseModel):
            out[name] = si_values(value)
        elif "unit" in extra and isinstance(value, float):
            out[name] = f"{value!r}{extra['unit']}"
        else:
            out[name] = model.model_dump(mode="json", include={name})[name]
    return out
