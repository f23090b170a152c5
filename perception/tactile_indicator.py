"""The tactile contact indicator of the sensorized finger (thesis §3.3.3).

The finger carries 12 photo-reflectors in a 6×2 array at 3.55 mm pitch
(§3.3.2). The indicator is the shift of the voltage-weighted centroid of the
taxels (Eq. 3.2) from its rest position (Eq. 3.1); its norm ‖I_c‖ relates to
the tangential force on the pad and is what insertion guards threshold.
"""

from __future__ import annotations

import numpy as np

__all__ = ["TAXEL_ROWS", "TAXEL_COLS", "TAXEL_PITCH", "taxel_coordinates", "centroid", "indicator", "indicator_norm"]

TAXEL_ROWS = 6
TAXEL_COLS = 2
TAXEL_PITCH = 3.55e-3
"""Distance between neighbouring taxels [m] (§3.3.2)."""


def taxel_coordinates() -> np.ndarray:
    """Mechanical coordinates (x_i, y_i) of the taxels, shape (6, 2, 2) [m], centred on the pad."""
    xs = (np.arange(TAXEL_ROWS) - (TAXEL_ROWS - 1) / 2) * TAXEL_PITCH
    ys = (np.arange(TAXEL_COLS) - (TAXEL_COLS - 1) / 2) * TAXEL_PITCH
    grid_x, grid_y = np.meshgrid(xs, ys, indexing="ij")
    return np.stack([grid_x, grid_y], axis=-1)


_COORDS = taxel_coordinates()


def centroid(voltages: np.ndarray) -> np.ndarray:
    """Voltage-weighted centroid (x_c, y_c) of a (6, 2) taxel frame [m] (Eq. 3.2)."""
    v = np.asarray(voltages, dtype=float).reshape(TAXEL_ROWS, TAXEL_COLS)
    total = float(v.sum())
    if total <= 0.0:
        return np.zeros(2)
    return (v[..., None] * _COORDS).sum(axis=(0, 1)) / total


def indicator(voltages: np.ndarray, rest_centroid: np.ndarray | None = None) -> np.ndarray:
    """The contact indicator I_c = (x_c − x_c0, y_c − y_c0) [m] (Eq. 3.1).

    ``rest_centroid`` defaults to the pad centre (a uniformly lit, unloaded pad).
    """
    rest = np.zeros(2) if rest_centroid is None else np.asarray(rest_centroid, dtype=float)
    return centroid(voltages) - rest


def indicator_norm(voltages: np.ndarray, rest_centroid: np.ndarray | None = None) -> float:
    """‖I_c‖ [m], the scalar used by insertion guards (§3.3.3)."""
    return float(np.linalg.norm(indicator(voltages, rest_centroid)))
