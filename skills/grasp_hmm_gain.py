"""grasp_hmm_gain — human-in-the-loop grasping to a grip-force level with an HMM-modulated shared-autonomy gain
(thesis ch. 5, Fig. 5.1, and ch. 6, Fig. 6.1).

At start the operator's intent decoder is calibrated from a cued open/close recording of the human interface
(§5.4.1). Then, every tick, :class:`~tactree.skills.shared_autonomy.SharedAutonomyLoop` turns the sEMG that arrived
into σ_db, the hand's readings into per-finger gains, and both into joint velocities Q̇ = Λ S_G σ_db (Eq. 5.7); the
reference finger's grip strength is fed back on the two motors of the band encoding. The gains come from

* the cell's ch. 5 phase HMMs on the tactile readings (``observation: tactile``, 2–4 states, gains evenly spaced
  from k_max to k_min, Eq. 5.3),
* its ch. 6 six-state HMMs on the velocity–force plane (``observation: velocity_force``, Eq. 6.7–6.9, gains
  k_max / (k_min + k_max)/2 / k_min by state class, §6.3.2),
* or one constant gain k_max (``controller: constant_gain``, the thesis's baseline).

With ``reference_speed`` no operator is read: the constant speed reference of the gain analysis (§5.5.4) closes
under the band and opens over it.

With ``level`` (LOW, MEDIUM, HIGH) instead of a ``target``, no number reaches the operator: the level is named to
them (:meth:`~tactree.backend.HumanInterface.instruct`), one motor vibrates at the duty ψ = grip / ``full_scale``
(Eq. 6.11), and they judge when it feels right (the recipe tasks, §5.4 and §6.3.4); the skill succeeds once the grip
has held still (within ± ``tolerance``) for ``hold`` seconds, reporting the grip it settled at as ``grip``.

The skill succeeds once the grip has stayed in ``target ± tolerance`` for ``hold`` seconds, reporting the §5.5.1
metrics (completion time T_c, overshoot f_os, effort M_e = ∫|σ| dt) and, where the fingertips measure 3-axis forces,
each finger's RI_max (§5.5.5), in its message and as :attr:`metrics` (so ``tactree bench`` tabulates them; a failed
run keeps them as they stood); it fails if the grip ever passes ``max_force`` (a crushed object). A stalled sEMG
stream makes the intent zero, so the hand holds its pose, and is reported. Every tick's loop state goes to the run
log (``/<hand>/grasp``, and ``/<hand>/<finger>/phase`` with the HMMs).

The phase models were trained at one sample rate (their files say which); the tick must be a whole multiple of
its period, and the chain then moves A^k between ticks.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from tactree.backend import Hand
from tactree.cell import VELOCITY_FORCE_FEATURES
from tactree.perception.grasp_quality import RiskTracker
from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.phase_gain import PhaseGain, ProbabilityFilter, evenly_spaced_gains
from tactree.perception.phase_model_file import load_phase_model
from tactree.perception.velocity_force_hmm import STATES as VELOCITY_FORCE_STATES
from tactree.perception.velocity_force_hmm import velocity_force_gains
from tactree.perception.vibrotactile import BandEncoding, BandHold, LevelEncoding, SteadyHold
from tactree.skills.base import Program, skill
from tactree.skills.common import HandSkill, SkillParams
from tactree.skills.shared_autonomy import GraspFigures, LoopStep, SharedAutonomyLoop, reference_intent
from tactree.topics import grasp_topic, phase_topic
from tactree.units import Duration

__all__ = ["GraspHmmGain", "GraspHmmGainParams", "MODEL_RATE"]

MODEL_RATE = 100.0
"""Sample rate of phase models whose file does not say [Hz]."""
STEADY_FLOOR = 0.2
"""In `level` mode, the least grip [N or V] that counts as a grasp held still (not the open hand at rest)."""


class GraspHmmGainParams(SkillParams):
    hand: str = Field("hand", description="the hand to drive")
    controller: Literal["shared_autonomy", "constant_gain"] = Field("shared_autonomy", description="HMM-modulated gains or the constant-gain baseline")
    observation: Literal["tactile", "velocity_force"] = Field("tactile", description="what the phase HMMs observe: the tactile "
                                                              "readings (ch. 5) or the velocity–force plane (ch. 6)")
    states: Literal[2, 3, 4, 6] = Field(3, description="which of the cell's phase models (by state count) modulate the gain: "
                                        "2–4 on tactile readings, 6 on the velocity–force plane")
    k_min: Annotated[float, Field(gt=0, description="gain of the last phase (touch sensitivity, Eq. 5.6)")] = 1.0
    k_max: Annotated[float, Field(gt=0, description="gain of the first phase (closure-time matching, Eq. 5.5); the constant gain")] = 4.0
    target: Annotated[float | None, Field(gt=0, description="grip strength to reach and hold [N on a force sensor, V on "
                                          "taxels], fed back by the band encoding")] = None
    level: Literal["LOW", "MEDIUM", "HIGH"] | None = Field(None, description="instead of a target, a level named to the "
                                                          "operator, who judges it from one motor whose duty is the grip (§5.4)")
    full_scale: Annotated[float, Field(gt=0, description="grip of full vibration in `level` mode, HIGH's (w_max of Eq. 6.11)")] = 3.0
    tolerance: Annotated[float, Field(gt=0, description="half-width of the band; in `level` mode, how still the grip must be")] = 0.1
    hold: Annotated[Duration, Field(gt=0, le=60, description="how long the grip must stay in the band (or still)")] = 5.0
    max_force: Annotated[float | None, Field(gt=0, description="grip strength that fails the skill (a crushed object)")] = None
    cutoff: Annotated[float, Field(gt=0, description="cut-off of the posteriors' first-order filter, Eq. 5.9 [Hz]")] = 2.0
    reference_speed: Annotated[float | None, Field(gt=0, le=1, description="drive with the constant speed reference of "
                                                   "§5.5.4 (|σ| = this) instead of the operator's sEMG")] = None

    @model_validator(mode="after")
    def _consistent(self) -> GraspHmmGainParams:
        if (self.target is None) == (self.level is None):
            raise ValueError("give exactly one of `target` and `level`")
        if self.level is not None and self.reference_speed is not None:
            raise ValueError("the speed reference closes on a `target`, not on a `level`")
        if self.k_min > self.k_max:
            raise ValueError(f"k_min {self.k_min:g} is above k_max {self.k_max:g}")
        if self.observation == "velocity_force" and self.states != len(VELOCITY_FORCE_STATES):
            raise ValueError(f"the velocity–force HMMs have {len(VELOCITY_FORCE_STATES)} states, not {self.states}")
        if self.observation == "tactile" and self.states == len(VELOCITY_FORCE_STATES):
            raise ValueError(f"{self.states} states is the velocity–force model: set observation: velocity_force")
        return self


@skill("grasp_hmm_gain", params=GraspHmmGainParams, resources={"hand": "{hand}"},
       summary="grasp to a grip-force level through sEMG with an HMM-modulated shared-autonomy gain (ch. 5–6)")
class GraspHmmGain(HandSkill):
    params: GraspHmmGainParams

    def stop_devices(self) -> None:
        """Hold the hand where it is and silence the motors."""
        super().stop_devices()
        if self.ctx.backend.human is not None:
            self.ctx.backend.human.stop()

    def program(self) -> Program:
        p = self.params
        backend = self.ctx.backend
        hand, human = self.hand(), backend.human
        decoder = None
        if p.reference_speed is None:
            if human is None:
                self.fail("this cell has no human interface to read sEMG from")
            raw, cues = human.calibration()
            decoder = IntentDecoder.calibrated(raw, cues)
        yield None  # the first tick's period tells the tick rate
        start = self.ctx.now()
        yield None
        period = self.ctx.now() - start
        phase = self._phase(hand, period) if p.controller == "shared_autonomy" else None
        if p.level is not None and human is not None:
            human.instruct(f"grip {p.level}")
        band = BandEncoding(p.target, p.tolerance) if p.target is not None else LevelEncoding(p.full_scale)
        loop = SharedAutonomyLoop(decoder, hand.synergy, hand.joint_fingers, band, phase=phase, constant_gain=p.k_max,
                                  observation=p.observation)
        held = BandHold(band, p.hold) if isinstance(band, BandEncoding) else SteadyHold(p.tolerance, p.hold, STEADY_FLOOR)
        aim = p.target if p.target is not None else p.full_scale
        figures = GraspFigures(aim, hand.fingers, self.ctx.now(),
                                None if hand.pad_normals is None else RiskTracker(hand.pad_normals, aim - p.tolerance))
        strength = 0.0
        while True:
            now = self.ctx.now()
            tactile = hand.tactile()
            if decoder is None:
                if human is not None:
                    human.emg()  # the operator is not read: drop what arrived rather than let it pile up
                assert isinstance(band, BandEncoding)  # the validator ties the speed reference to a target
                step = loop.tick(None, tactile, now, intent=reference_intent(band, strength, float(p.reference_speed)))
            else:
                step = loop.tick(human.emg(), tactile, now)
            hand.set_velocity(step.velocity)
            if human is not None:
                for motor, duty in zip(("under", "over"), step.duties, strict=True):
                    human.vibrate(motor, duty)
            strength = step.strength
            dropouts = None if decoder is None else decoder.dropouts
            ri = figures.update(step, tactile, now)
            self.metrics = figures.metrics(dropouts)
            if p.level is not None:  # no target to overshoot: the grip the operator settled at, and its peak
                self.metrics.pop("overshoot")
                self.metrics.update({"grip": strength, "peak_grip": figures.peak})
            self._report(hand, step, ri, phase, dropouts or 0)
            goal = f"{p.target:g} ± {p.tolerance:g}" if p.target is not None else f"{p.level} (ψ {step.duties[0]:.2f})"
            if p.max_force is not None and strength > p.max_force:
                self.fail(f"grip strength {strength:.2f} over max_force {p.max_force:g} (target {goal})")
            dropped = f"; sEMG out {dropouts}×" if dropouts else ""
            self.feedback_message = (f"grip {strength:.2f} → {goal}, σ_db {step.sigma_db:+.3f}, "
                                     f"λ {', '.join(f'{g:.2f}' for g in step.gains)}{dropped}")
            if held.update(strength, now):
                mode = p.controller if phase is None else f"{p.controller}, {p.states} states on {p.observation}"
                if p.target is None:
                    return f"held {p.level} at {strength:.2f} for {p.hold:g} s ({mode}): {figures.summary(overshoot=False)}{dropped}"
                return f"held {goal} for {p.hold:g} s ({mode}): {figures.summary()}{dropped}"
            yield None

    def _report(self, hand: Hand, step: LoopStep, risk: np.ndarray, phase: PhaseGain | None, dropouts: int) -> None:
        """The tick's loop state, and each finger's phase posterior, for the run log."""
        p = self.params
        gains = np.broadcast_to(step.gains, (len(hand.fingers),))
        self.ctx.memory.report(grasp_topic(hand.name), "tactree_msgs/GraspLoop", hand.name, {
            "target": float("nan") if p.target is None else p.target,  # a level has no number
            "tolerance": p.tolerance, "strength": step.strength, "sigma": step.sigma, "sigma_db": step.sigma_db,
            "duty_under": step.duties[0], "duty_over": step.duties[1], "fingers": list(hand.fingers),
            "gains": [float(g) for g in gains], "risk": [float(r) for r in risk], "dropouts": dropouts})
        if phase is None or phase.smoothing.value is None:
            return
        names = ([s.replace(" ", "_") for s in VELOCITY_FORCE_STATES] if p.observation == "velocity_force"
                 else [f"s{j + 1}" for j in range(p.states)])
        for finger, posterior in zip(hand.fingers, np.atleast_2d(phase.smoothing.value), strict=True):
            self.ctx.memory.report(phase_topic(hand.name, finger), "tactree_msgs/HmmPosterior", f"{hand.name}_{finger}_tip", {
                "model": f"{p.observation}_{p.states}", "states": names, "probabilities": [float(x) for x in posterior],
                "most_likely": int(np.argmax(posterior))})

    def _phase(self, hand: Hand, period: float) -> PhaseGain:
        p = self.params
        setup = self.ctx.cell.hand
        files = None if setup is None else setup.models_for(p.states, p.observation)
        if files is None:
            have = sorted(f"{m.states} on {m.observation}" for m in setup.phase_models) if setup is not None else []
            self.fail(f"the cell has no {p.states}-state phase models on {p.observation}" + (f" (it has {', '.join(have)})" if have else ""))
        features = VELOCITY_FORCE_FEATURES if p.observation == "velocity_force" else hand.features
        entries = [load_phase_model(Path(f), features=features, gains=p.states) for f in files]
        rate = float(entries[0].notes.get("rate", MODEL_RATE))
        steps = round(period * rate)
        if steps < 1 or abs(period * rate - steps) > 0.01:
            self.fail(f"the phase models were trained at {rate:g} Hz; the tick ({1 / period:g} Hz) must be a whole divisor of it")
        gains = (velocity_force_gains(p.k_min, p.k_max) if p.observation == "velocity_force"
                 else evenly_spaced_gains(p.k_min, p.k_max, p.states))
        return PhaseGain([e.model for e in entries], gains, alpha=ProbabilityFilter.with_cutoff(p.cutoff, 1 / period).alpha, steps=steps)
