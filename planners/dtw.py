"""Dynamic time warping: how a demonstration's timing is mapped onto a reference's, so that the same phase falls at
the same time in every demonstration (the alignment of thesis §6.3.5 and §7.4.1)."""

from __future__ import annotations

import numpy as np

__all__ = ["dtw_path", "warp_onto"]


def dtw_path(a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """The dynamic-time-warping path between sequences ``a`` and ``b`` (Euclidean cost), as index pairs."""
    cost = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    n, m = cost.shape
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        row, prev = acc[i], acc[i - 1]
        for j in range(1, m + 1):
            row[j] = cost[i - 1, j - 1] + min(prev[j], prev[j - 1], row[j - 1])
    i, j, path = n, m, []
    while i > 0 and j > 0:
        path.append((i - 1, j - 1))
        step = int(np.argmin([acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1]]))
        i, j = (i - 1, j - 1) if step == 0 else (i - 1, j) if step == 1 else (i, j - 1)
    return path[::-1]


def warp_onto(reference: np.ndarray, demo: np.ndarray, keys: np.ndarray, stride: int) -> np.ndarray:
    """``demo`` (samples × features) warped onto ``reference``'s time axis, matching them on the features ``keys``
    (already scaled comparably) at one sample in ``stride``; the result has ``reference``'s length, every feature
    interpolated at the matched times."""
    ref = reference[::stride][:, keys]
    path = dtw_path(ref, demo[::stride][:, keys])
    # for each coarse reference sample, the mean matched coarse demonstration sample; then at the full rate
    matched = np.array([np.mean([j for i, j in path if i == k]) for k in range(len(ref))]) * stride
    where = np.interp(np.arange(len(reference)) / stride, np.arange(len(ref)), matched)
    return np.stack([np.interp(where, np.arange(len(demo)), demo[:, c]) for c in range(demo.shape[1])], axis=1)
