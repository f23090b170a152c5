"""The simulated arm with elastic cords (thesis §2.3): its wrist sensor reads what the analytic spring model gives on
the same path, reads nothing without cords, and refuses key points out of reach."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.planners.elastic_cords import Cord, SpringForces
from tactree.sim.cord_probe import CordProbe
from tactree.sim.ik import Unreachable

AGREEMENT = 0.1
"""Tolerance between the simulated wrist reading and K (C − x) at the commanded key point [N]."""


@pytest.mark.parametrize("cords", [[Cord((0.6, 0.5, 0.4), 20.0)], [Cord((0.5, 0.0, 1.0), 15.0), Cord((0.5, -0.6, 0.3), 10.0)]])
def test_the_wrist_reads_the_analytic_spring_force_on_the_same_path(cords: list[Cord]) -> None:
    path = np.linspace([0.5, -0.2, 0.3], [0.45, 0.2, 0.45], 5)
    measured = CordProbe(cords).execute(path)
    expected = SpringForces(cords)(path)
    assert np.max(np.abs(measured - expected)) < AGREEMENT
    assert np.linalg.norm(expected, axis=1).min() > 3.0  # forces of the thesis's range, not a trivial agreement


def test_without_cords_the_tared_wrist_reads_nothing() -> None:
    probe = CordProbe([])
    forces = probe.execute(np.linspace([0.5, -0.2, 0.3], [0.45, 0.2, 0.45], 3))
    assert np.max(np.abs(forces)) < 0.05


def test_a_key_point_out_of_reach_is_refused() -> None:
    with pytest.raises(Unreachable, match="out of the arm's reach"):
        CordProbe([Cord((0.6, 0.0, 0.0), 8.0)]).execute(np.array([[2.0, 0.0, 0.3]]))
