"""The tactile contact indicator of the sensorized finger (thesis §3.3.3, Eq. 3.1–3.2), on hand-computed frames.

The 6 × 2 taxels sit at 3.55 mm pitch, centred on the pad, so their
coordinates are x ∈ {±1.775, ±5.325, ±8.875} mm (rows) and y ∈ {±1.775} mm
(columns). The centroid is Σ vᵢ·(xᵢ, yᵢ) / Σ vᵢ (Eq. 3.2) and the indicator is
its shift from the rest centroid (Eq. 3.1).
"""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.tactile_indicator import (
    TAXEL_COLS,
    TAXEL_PITCH,
    TAXEL_ROWS,
    centroid,
    indicator,
    indicator_norm,
    taxel_coordinates,
)

MM = 1e-3
ROW_X = [-8.875, -5.325, -1.775, 1.775, 5.325, 8.875]  # mm
COL_Y = [-1.775, 1.775]  # mm


def frame(**lit: float) -> np.ndarray:
    """A (6, 2) frame of zeros with ``r<row>c<col>=volts`` set."""
    v = np.zeros((TAXEL_ROWS, TAXEL_COLS))
    for key, volts in lit.items():
        row, col = key[1:].split("c")
        v[int(row), int(col)] = volts
    return v


def test_taxel_grid_is_6_by_2_at_3_55_mm_pitch_centred_on_the_pad():
    coords = taxel_coordinates()
    assert coords.shape == (6, 2, 2)
    assert TAXEL_PITCH == pytest.approx(3.55 * MM)
    assert coords[:, 0, 0] / MM == pytest.approx(ROW_X)
    assert coords[0, :, 1] / MM == pytest.approx(COL_Y)
    assert coords.reshape(-1, 2).mean(axis=0) == pytest.approx([0.0, 0.0])


@pytest.mark.parametrize(
    ("lit", "expected_mm"),
    [
        ({"r5c1": 1.0}, (8.875, 1.775)),  # one taxel: the centroid is that taxel
        ({"r0c0": 2.5}, (-8.875, -1.775)),
        ({"r0c0": 1.0, "r5c0": 3.0}, ((-8.875 + 3 * 8.875) / 4, -1.775)),  # (1·x0 + 3·x5) / 4 = 4.4375
        ({"r4c0": 2.0, "r4c1": 2.0}, (5.325, 0.0)),  # a lit row: on the pad's mid-line
        ({"r2c0": 1.0, "r3c1": 1.0}, (0.0, 0.0)),  # symmetric pair
        ({"r1c1": 1.0, "r3c0": 1.0, "r5c1": 2.0}, ((-5.325 + 1.775 + 2 * 8.875) / 4, (1.775 - 1.775 + 2 * 1.775) / 4)),
    ],
)
def test_centroid_matches_eq_3_2_on_hand_computed_frames(lit, expected_mm):
    assert centroid(frame(**lit)) / MM == pytest.approx(expected_mm)


def test_centroid_does_not_depend_on_the_overall_voltage_scale():
    v = frame(r1c1=0.3, r3c0=0.7, r5c1=1.1)
    assert centroid(5.0 * v) == pytest.approx(centroid(v))


def test_centroid_accepts_a_flat_frame_of_12_taxels():
    v = frame(r0c0=1.0, r5c0=3.0)
    assert centroid(v.ravel()) == pytest.approx(centroid(v))


def test_indicator_is_zero_at_rest():
    rest = np.full((6, 2), 0.2)
    assert centroid(rest) == pytest.approx([0.0, 0.0])
    assert indicator(rest) == pytest.approx([0.0, 0.0])
    assert indicator_norm(rest) == pytest.approx(0.0)


@pytest.mark.parametrize(("row", "sign"), [(5, +1.0), (0, -1.0)])
def test_pressure_at_one_end_shifts_the_indicator_towards_it(row, sign):
    v = np.full((6, 2), 0.2)
    v[row, :] += 0.6
    # Σv = 12·0.2 + 2·0.6 = 3.6 V; Σv·x = 0 (uniform part) + 2·0.6·(±8.875 mm) = ±10.65 mm·V
    expected_x = sign * 10.65 / 3.6
    assert indicator(v) / MM == pytest.approx([expected_x, 0.0])
    assert indicator_norm(v) / MM == pytest.approx(abs(expected_x))  # 2.9583 mm


def test_sideways_pressure_shifts_the_indicator_along_y():
    v = np.full((6, 2), 0.2)
    v[:, 1] += 0.4
    # Σv = 2.4 + 6·0.4 = 4.8 V; Σv·y = 6·0.4·1.775 mm = 4.26 mm·V → y = 0.8875 mm
    assert indicator(v) / MM == pytest.approx([0.0, 0.8875])


def test_indicator_is_measured_from_the_given_rest_centroid():
    v = frame(r5c1=1.0)
    rest = np.array([1.0, 0.5]) * MM
    assert indicator(v, rest) / MM == pytest.approx([8.875 - 1.0, 1.775 - 0.5])
    assert indicator_norm(v, rest) / MM == pytest.approx(np.hypot(7.875, 1.275))
    assert indicator_norm(v, centroid(v)) == pytest.approx(0.0)


def test_all_zero_voltages_give_a_zero_centroid_without_dividing_by_zero():
    with np.errstate(all="raise"):
        assert centroid(np.zeros((6, 2))) == pytest.approx([0.0, 0.0])
        assert indicator_norm(np.zeros((6, 2))) == 0.0
