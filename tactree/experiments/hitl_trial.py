"""One trial of the fixed hand–object experiment of thesis §5.4.2, in the simulation: a simulated operator, calibrated
first, grasps the hung object with the simulated hand through the shared-autonomy loop and must hold the grip
strength in ``target ± 0.1`` for 5 s, feeling only the two-motor band encoding.

The metrics are those of §5.5.1: completion time T_c (from the start to the end of the 5 s hold), overshoot
f_os = max(f_ext − target) up to then, and effort M_e = ∫|σ| dt (σ of Eq. 5.11); on the AR10 also the risk of
instability of §5.5.5 per sensorized finger (RI_max from the first reach of the band's lower bound, and the final RI).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from tactree.cell import HandKind
from tactree.perception.grasp_quality import RiskTracker
from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.phase_gain import PhaseGain, ProbabilityFilter
from tactree.perception.phase_hmm import PhaseModel
from tactree.perception.vibrotactile import BandEncoding, BandHold
from tactree.sim.hands import build_hand
from tactree.sim.operator import SimulatedOperator, Subject
from tactree.skills.shared_autonomy import GraspFigures, SharedAutonomyLoop, reference_intent

__all__ = ["TrialResult", "fixed_object_trial", "TICK", "HOLD_TIME", "PROBABILITY_CUTOFF"]

TICK = 0.01
"""Loop period [s] (the rate the HMMs' training data were recorded at)."""
HOLD_TIME = 5.0
"""Time the grip must stay in the band [s] (§5.4.2)."""
PROBABILITY_CUTOFF = 2.0
"""Cut-off of the Eq. 5.9 filter on the posteriors [Hz]."""


@dataclass(frozen=True)
class TrialResult:
    success: bool
    completion_time: float
    """T_c [s]; the time-out when the trial failed."""
    overshoot: float
    """f_os [N or V]; negative when the grip never passed the target."""
    effort: float
    """M_e = ∫|σ| dt."""
    risk_max: np.ndarray | None = None
    """RI_max per sensorized finger from the first reach of the band's lower bound on (AR10; NaN if never reached)."""
    risk_final: np.ndarray | None = None
    """RI per sensorized finger at the end, averaged over its last 0.5 s (AR10)."""
    trace: dict[str, np.ndarray] = field(default_factory=dict)
    """Per tick (when recorded): ``t``, ``strength``, ``sigma``, ``gain``, the MAP phase ``state`` of the
    reference finger (−1 without phase models) and its ``risk`` (RI, NaN on the gripper or out of contact)."""


def fixed_object_trial(kind: HandKind, subject: Subject | None, target: float, *, models: Sequence[PhaseModel] | None = None,
                       gains: np.ndarray | None = None, constant_gain: float = 1.0, seed: int = 0, timeout: float = 60.0,
                       record: bool = False, reference_speed: float | None = None,
                       observation: Literal["tactile", "velocity_force"] = "tactile") -> TrialResult:
    """Run one trial: the phase models (one per sensorized finger) and their gains, or a constant gain without them;
    ``observation`` says what the models observe (the tactile readings of ch. 5, or ch. 6's [v, ‖T‖]).

    With ``reference_speed`` the subject is replaced by the constant speed reference of §5.5.4: the intent is
    −reference_speed (closing) while the grip is under the band, +reference_speed over it and 0 inside."""
    if subject is None and reference_speed is None:
        raise ValueError("a trial needs a subject or a reference speed")
    rig = build_hand(kind, seed)
    operator = SimulatedOperator(subject, np.random.default_rng(seed)) if subject is not None and reference_speed is None else None
    decoder = None
    if operator is not None:
        raw, cues = operator.calibration()
        decoder = IntentDecoder.calibrated(raw, cues)
    phase = None
    if models is not None:
        if gains is None:
            raise ValueError("phase models need their gains")
        phase = PhaseGain(list(models), gains, alpha=ProbabilityFilter.with_cutoff(PROBABILITY_CUTOFF, 1 / TICK).alpha)
    band = BandEncoding(target)
    loop = SharedAutonomyLoop(decoder, rig.synergy, rig.joint_fingers, band, phase=phase, constant_gain=constant_gain,
                              observation=observation)
    motors = (False, False)
    held = BandHold(band, HOLD_TIME)
    normals = rig.pad_normals
    risk = None if normals is None else RiskTracker(normals, target - band.tolerance)
    figures = GraspFigures(target, rig.fingers, 0.0, risk)
    t, strength = 0.0, 0.0
    trace: dict[str, list[float]] = {"t": [], "strength": [], "sigma": [], "gain": [], "state": [], "risk": []}

    def result(success: bool, at: float) -> TrialResult:
        return TrialResult(success, at, figures.overshoot, figures.effort, None if risk is None else risk.maximum,
                           None if risk is None else risk.final, {k: np.array(v) for k, v in trace.items()})

    while t < timeout:
        tactile = rig.tactile()
        if operator is None:
            step = loop.tick(None, tactile, t, intent=reference_intent(band, strength, float(reference_speed)))
        else:
            step = loop.tick(operator.emg(TICK, motors), tactile, t)
        strength = step.strength
        ri = figures.update(step, tactile, t, dt=TICK)
        rig.command_velocity(step.velocity, TICK)
        rig.step(TICK)
        motors = step.motors
        t += TICK
        if record:
            posterior = None if phase is None else phase.forward.posterior
            state = -1 if posterior is None else int(np.argmax(np.atleast_2d(posterior)[0]))
            for key, value in (("t", t), ("strength", step.strength), ("sigma", step.sigma), ("gain", float(step.gains[0])),
                               ("state", state), ("risk", float(ri[0]))):
                trace[key].append(value)
        if held.update(step.strength, t):
            return result(True, t)
    return result(False, timeout)
