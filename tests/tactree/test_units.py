"""Physical quantities (``tactree.units``): every kind and unit converted to SI,
the bare unit of each field, and the errors for values that are not quantities.
"""

from __future__ import annotations

import math

import pytest
from pydantic import TypeAdapter, ValidationError

from tactree.units import (
    UNITS,
    AngleDeg,
    Duration,
    Force,
    Length,
    LengthMM,
    Velocity,
    parse_quantity,
    si_values,
)

CASES = [
    # kind, written, SI value
    ("duration", "20s", 20.0),
    ("duration", "500ms", 0.5),
    ("duration", "2min", 120.0),
    ("duration", "1.5h", 5400.0),
    ("force", "15N", 15.0),
    ("force", "250mN", 0.25),
    ("force", "2kN", 2000.0),
    ("length", "1.2m", 1.2),
    ("length", "4cm", 0.04),
    ("length", "5mm", 0.005),
    ("velocity", "0.3m/s", 0.3),
    ("velocity", "10mm/s", 0.01),
    ("velocity", "5cm/s", 0.05),
    ("angle", "1.5rad", 1.5),
    ("angle", "180deg", math.pi),
    ("compliance", "0.002m/N", 0.002),
    ("compliance", "0.5mm/N", 0.0005),
]


def test_cases_cover_every_unit_of_every_kind() -> None:
    covered = {(kind, _unit_of(written)) for kind, written, _ in CASES}
    assert covered == {(kind, unit) for kind, (_, factors) in UNITS.items() for unit in factors}


def _unit_of(written: str) -> str:
    return written.lstrip("0123456789.+-eE ")


@pytest.mark.parametrize(("kind", "written", "si"), CASES)
def test_every_unit_converts_to_si(kind: str, written: str, si: float) -> None:
    assert parse_quantity(written, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize("kind", sorted(UNITS))
def test_bare_number_is_read_in_the_si_unit(kind: str) -> None:
    assert parse_quantity(3, kind) == 3.0
    assert parse_quantity(2.5, kind) == 2.5
    assert parse_quantity("2.5", kind) == 2.5


@pytest.mark.parametrize(
    ("written", "si"),
    [("10 s", 10.0), ("  -2.5ms ", -2.5e-3), ("+3s", 3.0), (".5s", 0.5), ("5.s", 5.0), ("1e3ms", 1.0), ("2.5E-1min", 15.0)],
)
def test_number_formats(written: str, si: float) -> None:
    assert parse_quantity(written, "duration") == pytest.approx(si)


def test_explicit_bare_unit_applies_to_bare_numbers_only() -> None:
    assert parse_quantity(90, "angle", bare="deg") == pytest.approx(math.pi / 2)
    assert parse_quantity("90", "angle", bare="deg") == pytest.approx(math.pi / 2)
    assert parse_quantity("1rad", "angle", bare="deg") == 1.0
    assert parse_quantity(5, "length", bare="mm") == pytest.approx(0.005)
    assert parse_quantity("5m", "length", bare="mm") == 5.0


@pytest.mark.parametrize(
    ("alias", "bare", "written", "si"),
    [
        (AngleDeg, 90, "90deg", math.pi / 2),
        (LengthMM, 5, "5mm", 0.005),
        (Length, 0.5, "50cm", 0.5),
        (Duration, 2, "2000ms", 2.0),
        (Force, 3, "3000mN", 3.0),
        (Velocity, 0.02, "20mm/s", 0.02),
    ],
)
def test_annotated_types_use_their_bare_unit(alias: object, bare: float, written: str, si: float) -> None:
    adapter = TypeAdapter(alias)
    assert adapter.validate_python(bare) == pytest.approx(si)
    assert adapter.validate_python(written) == pytest.approx(si)


def test_annotated_types_declare_units_in_the_schema() -> None:
    schema = TypeAdapter(AngleDeg).json_schema()
    assert schema["unit"] == "rad"
    assert schema["bare_unit"] == "deg"
    assert schema["quantity"] == "angle"
    assert TypeAdapter(LengthMM).json_schema()["bare_unit"] == "mm"
    assert TypeAdapter(Length).json_schema()["bare_unit"] == "m"


@pytest.mark.parametrize("value", [True, False])
@pytest.mark.parametrize("kind", sorted(UNITS))
def test_booleans_are_rejected(kind: str, value: bool) -> None:
    with pytest.raises(ValueError, match=f"expected an? {kind}, got a boolean"):
        parse_quantity(value, kind)


@pytest.mark.parametrize(
    ("kind", "written", "accepted"),
    [
        ("duration", "5kg", "s, ms, min, h"),
        ("force", "5lbf", "N, mN, kN"),
        ("length", "3ft", "m, cm, mm"),
        ("velocity", "2km/h", "m/s, mm/s, cm/s"),
        ("angle", "10grad", "rad, deg"),
        ("length", "5ms", "m, cm, mm"),
        ("duration", "5S", "s, ms, min, h"),
    ],
)
def test_unknown_unit_lists_the_accepted_units(kind: str, written: str, accepted: str) -> None:
    unit = _unit_of(written)
    with pytest.raises(ValueError) as info:
        parse_quantity(written, kind)
    assert str(info.value) == f"unknown {kind} unit `{unit}`; use one of {accepted}"


def test_unknown_bare_unit_is_rejected() -> None:
    with pytest.raises(ValueError, match="unknown length unit `in`"):
        parse_quantity(1, "length", bare="in")


@pytest.mark.parametrize("written", ["fast", "", "mm", "5 5s", "1,5s", "5s5", "inf", "nan", "0x10s"])
def test_text_that_is_not_a_quantity(written: str) -> None:
    with pytest.raises(ValueError) as info:
        parse_quantity(written, "duration")
    assert str(info.value) == f"expected a duration such as `1.5s` (units: s, ms, min, h), got `{written}`"


@pytest.mark.parametrize("value", [None, [1, "s"], {"value": 1}])
def test_other_types_are_rejected(value: object) -> None:
    with pytest.raises(ValueError, match=r"expected a force \(units: N, mN, kN\)"):
        parse_quantity(value, "force")


@pytest.mark.parametrize("value", [math.inf, -math.inf, math.nan, "1e999", "-1e999mm"])
def test_non_finite_values_are_rejected(value: object) -> None:
    with pytest.raises(ValueError, match="length must be finite"):
        parse_quantity(value, "length")


def test_huge_integer_is_a_value_error_not_an_overflow() -> None:
    # YAML reads a 400-digit number as a Python int; float() of it overflows.
    with pytest.raises(ValueError):
        parse_quantity(10**400, "duration")


def test_rejection_surfaces_as_a_pydantic_validation_error() -> None:
    with pytest.raises(ValidationError, match="unknown duration unit `kg`"):
        TypeAdapter(Duration).validate_python("5kg")


def test_si_values_validate_back_to_the_same_model_where_a_plain_dump_does_not() -> None:
    from tactree.faults import SimFaults

    faults = SimFaults.model_validate({"branch_pose": {"position": "2mm", "yaw": "2deg"}, "proximity_noise": 1.0, "ft_bias": 0.5,
                                       "dead_taxels": 2, "shift": {"clip2": [1.0, 0.0, 3.0]}})
    assert SimFaults.model_validate(si_values(faults)) == faults
    assert SimFaults.model_validate(faults.model_dump()) != faults  # bare numbers read back in mm and degrees
