"""grasp_hmm_gain — human-in-the-loop grasping to a grip-force level with an HMM-modulated shared-autonomy gain
(thesis ch. 5, Fig. 5.1).

At start the operator's intent decoder is calibrated from a cued open/close recording of the human interface
(§5.4.1). Then, every tick, :class:`~tactree.skills.shared_autonomy.SharedAutonomyLoop` turns the sEMG that arrived
into σ_db, the hand's tactile readings into per-finger gains (the cell's trained phase HMMs, or one constant gain:
the thesis's baseline), and both into joint velocities Q̇ = Λ S_G σ_db (Eq. 5.7); the reference finger's grip
strength is fed back on the two motors of the band encoding. The skill succeeds once the grip has stayed in
``target ± tolerance`` for ``hold`` seconds, and fails if it ever passes ``max_force`` (a crushed object). A
stalled sEMG stream makes the intent zero, so the hand holds its pose, and is reported.

The phase models were trained at one sample rate (their files say which); the tick must be a whole multiple of
its period, and the chain then moves A^k between ticks.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from tactree.backend import Hand
from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.muscle_synergy import calibrate
from tactree.perception.phase_gain import PhaseGain, ProbabilityFilter, evenly_spaced_gains
from tactree.perception.phase_model_file import load_phase_model
from tactree.perception.semg import EmgProcessor
from tactree.perception.vibrotactile import BandEncoding, BandHold
from tactree.skills.base import Program, SkillBehaviour, skill
from tactree.skills.common import SkillParams
from tactree.skills.shared_autonomy import SharedAutonomyLoop
from tactree.trees.units import Duration

__all__ = ["GraspHmmGain", "GraspHmmGainParams", "MODEL_RATE"]

MODEL_RATE = 100.0
"""Sample rate of phase models whose file does not say [Hz]."""


class GraspHmmGainParams(SkillParams):
    hand: str = Field("hand", description="the hand to drive")
    controller: Literal["shared_autonomy", "constant_gain"] = Field("shared_autonomy", description="HMM-modulated gains or the constant-gain baseline")
    states: Literal[2, 3, 4] = Field(3, description="which of the cell's phase models (by state count) modulate the gain")
    k_min: Annotated[float, Field(gt=0, description="gain of the last phase (touch sensitivity, Eq. 5.6)")] = 1.0
    k_max: Annotated[float, Field(gt=0, description="gain of the first phase (closure-time matching, Eq. 5.5); the constant gain")] = 4.0
    target: Annotated[float, Field(gt=0, description="grip strength to reach and hold [N on a force sensor, V on taxels]")]
    tolerance: Annotated[float, Field(gt=0, description="half-width of the band")] = 0.1
    hold: Annotated[Duration, Field(gt=0, le=60, description="how long the grip must stay in the band")] = 5.0
    max_force: Annotated[float | None, Field(gt=0, description="grip strength that fails the skill (a crushed object)")] = None
    cutoff: Annotated[float, Field(gt=0, description="cut-off of the posteriors' first-order filter, Eq. 5.9 [Hz]")] = 2.0


@skill("grasp_hmm_gain", params=GraspHmmGainParams, resources={"hand": "{hand}"},
       summary="grasp to a grip-force level through sEMG with an HMM-modulated shared-autonomy gain (ch. 5)")
class GraspHmmGain(SkillBehaviour):
    params: GraspHmmGainParams

    def stop_devices(self) -> None:
        """Hold the hand where it is and silence the motors."""
        backend = self.ctx.backend
        if self.params is not None and self.params.hand in backend.hands:
            backend.hands[self.params.hand].stop()
        if backend.human is not None:
            backend.human.stop()

    def program(self) -> Program:
        p = self.params
        backend = self.ctx.backend
        hands = backend.hands
        if p.hand not in hands:
            self.fail(f"no hand `{p.hand}` in this cell" + (f" (it has {', '.join(hands)})" if hands else " (it has none)"))
        if p.k_min > p.k_max:
            self.fail(f"k_min {p.k_min:g} is above k_max {p.k_max:g}")
        hand, human = hands[p.hand], backend.human
        if human is None:
            self.fail("this cell has no human interface to read sEMG from")
        raw, cues = human.calibration()
        decoder = IntentDecoder(calibrate(EmgProcessor().process(raw), cues))
        yield None  # the first tick's period tells the tick rate
        start = self.ctx.now()
        yield None
        period = self.ctx.now() - start
        phase = self._phase(hand, period) if p.controller == "shared_autonomy" else None
        loop = SharedAutonomyLoop(decoder, hand.synergy, hand.joint_fingers, BandEncoding(p.target, p.tolerance),
                                  phase=phase, constant_gain=p.k_max)
        held = BandHold(loop.feedback, p.hold)
        began, peak = self.ctx.now(), 0.0
        while True:
            now = self.ctx.now()
            step = loop.tick(human.emg(), hand.tactile(), now)
            hand.set_velocity(step.velocity)
            for motor, duty in zip(("under", "over"), step.duties, strict=True):
                human.vibrate(motor, duty)
            peak = max(peak, step.strength)
            if p.max_force is not None and step.strength > p.max_force:
                self.fail(f"grip strength {step.strength:.2f} over max_force {p.max_force:g} (target {p.target:g})")
            dropped = f"; sEMG out {decoder.dropouts}×" if decoder.dropouts else ""
            self.feedback_message = (f"grip {step.strength:.2f} → {p.target:g} ± {p.tolerance:g}, σ_db {step.sigma_db:+.3f}, "
                                     f"λ {', '.join(f'{g:.2f}' for g in step.gains)}{dropped}")
            if held.update(step.strength, now):
                return (f"held {p.target:g} ± {p.tolerance:g} for {p.hold:g} s after {now - began:.1f} s "
                        f"(peak {peak:.2f}, {p.controller}{'' if phase is None else f', {p.states} states'}){dropped}")
            yield None

    def _phase(self, hand: Hand, period: float) -> PhaseGain:
        p = self.params
        setup = self.ctx.cell.hand
        files = None if setup is None else setup.models_for(p.states)
        if files is None:
            have = sorted(m.states for m in setup.phase_models) if setup is not None else []
            self.fail(f"the cell has no {p.states}-state phase models" + (f" (it has {have})" if have else ""))
        entries = [load_phase_model(Path(f), features=hand.features, gains=p.states) for f in files]
        rate = float(entries[0].notes.get("rate", MODEL_RATE))
        steps = round(period * rate)
        if steps < 1 or abs(period * rate - steps) > 0.01:
            self.fail(f"the phase models were trained at {rate:g} Hz; the tick ({1 / period:g} Hz) must be a whole divisor of it")
        return PhaseGain([e.model for e in entries], evenly_spaced_gains(p.k_min, p.k_max, p.states),
                         alpha=ProbabilityFilter.with_cutoff(p.cutoff, 1 / period).alpha, steps=steps)
