"""gmr_motion — reproduce a force-aware skill learned from demonstrations (thesis §6.3.5): motion and grip from an HMM
over y = [x_R, ẋ_R, q̇_G, f_G] (Eq. 6.13–6.14), regressed by GMR on the task phase.

Every tick the phase α_t (:meth:`~tactree.planners.hmm_gmr.HmmGmr.phase`) weighs each state's conditional means
(the HMM-weighted regression; ``inputs`` adds measured features to condition on), which give the reference position
x̂ and velocity ẋ̂ of the tool-centre point and the gripper's velocity q̇̂_G. The arm is commanded

    ẋ = ẋ̂ + k_x (x̂ − x_R),

and the gripper q̇_G = q̇̂_G + k_f (f̂ − f_G) while the most likely state's grip μ^{f_G} = f̂ says the block is held
(above ``contact``): the demonstrated force is the target, whatever closure reaches it, so a thinner block is held as
firmly as the demonstrated one (Fig. 6.9c). The skill succeeds once the motion's expected duration has passed,
reporting how closely the grip followed its reference, and fails if the grip passes ``max_force`` or a held block
slips out (once gripped, the grip under a third of ``contact`` for 0.3 s while the reference still holds it).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from tactree.errors import SpecError
from tactree.hmm_file import read_hmm_file
from tactree.perception.vibrotactile import grip_strength
from tactree.planners.hmm_gmr import HmmGmr
from tactree.skills.base import Program, skill
from tactree.skills.common import SkillParams, VelocityArmSkill
from tactree.topics import phase_topic

__all__ = ["GmrMotion", "GmrMotionParams", "REGRESSED"]

REGRESSED = ("x", "y", "z", "vx", "vy", "vz", "gripper_velocity")
"""What the regression returns: the reference position, velocity and gripper velocity."""
SLIP_TIME = 0.3
"""How long a held grip must stay lost to count as a slip [s]."""


class GmrMotionParams(SkillParams):
    model: str = Field(description="the cell's motion model (`hand.motion_models`) to reproduce")
    arm: str = Field("panda", description="the velocity arm to drive")
    hand: str = Field("hand", description="the gripper to drive and read")
    inputs: list[Literal["grip"]] = Field(default_factory=list, description="measured features to condition the regression "
                                          "on besides the phase: the grip (the rest of y is what it returns)")
    position_gain: Annotated[float, Field(ge=0, le=20, description="k_x: pull toward the reference position [1/s]")] = 2.0
    force_gain: Annotated[float, Field(ge=0, le=10, description="k_f: gripper closure rate per unit of grip error [closure/s per V]")] = 0.5
    contact: Annotated[float, Field(gt=0, description="reference grip above which the block counts as held [V]")] = 0.3
    max_force: Annotated[float | None, Field(gt=0, description="grip strength that fails the skill (a crushed object)")] = None


@skill("gmr_motion", params=GmrMotionParams, resources={"arm": "{arm}", "hand": "{hand}"},
       summary="reproduce motion and grip force learned from demonstrations: HMM + GMR (§6.3.5)")
class GmrMotion(VelocityArmSkill):
    params: GmrMotionParams

    def stop_devices(self) -> None:
        """Hold the arm and the gripper where they are."""
        super().stop_devices()
        if self.params is not None and self.params.hand in self.ctx.backend.hands:
            self.ctx.backend.hands[self.params.hand].stop()

    def program(self) -> Program:
        p = self.params
        backend = self.ctx.backend
        arm = self.velocity_arm()
        if p.hand not in backend.hands:
            self.fail(f"no hand `{p.hand}` in this cell")
        hand = backend.hands[p.hand]
        model = self._model()
        span = float(np.max(np.abs(hand.synergy)))
        start = self.ctx.now()
        lost_since: float | None = None
        gripped = False
        errors: list[float] = []
        peak = 0.0
        while True:
            t = self.ctx.now() - start
            grip = grip_strength(hand.tactile()[0])
            peak = max(peak, grip)
            step = model.step(t, np.full(len(p.inputs), grip))
            ref = dict(zip(REGRESSED, step.outputs, strict=True))
            x_hat = np.array([ref["x"], ref["y"], ref["z"]])
            v_hat = np.array([ref["vx"], ref["vy"], ref["vz"]])
            arm.set_velocity(v_hat + p.position_gain * (x_hat - arm.position()))
            closing = ref["gripper_velocity"]
            held = step.grip > p.contact
            if held:
                closing += p.force_gain * (step.grip - grip)
                errors.append(grip - step.grip)
            hand.set_velocity(np.full(hand.synergy.shape, closing * span))
            self._report(hand.name, step.alpha, step.state)
            self.metrics = _figures(errors, peak)
            if p.max_force is not None and grip > p.max_force:
                self.fail(f"grip strength {grip:.2f} over max_force {p.max_force:g} (state {step.state + 1}, reference {step.grip:.2f})")
            gripped = held and (gripped or grip >= p.contact)
            slipping = gripped and grip < p.contact / 3
            lost_since = (t if lost_since is None else lost_since) if slipping else None
            if lost_since is not None and t - lost_since >= SLIP_TIME:
                self.fail(f"the block slipped out of the gripper: grip {grip:.2f} V where state {step.state + 1} holds {step.grip:.2f} V")
            self.feedback_message = f"state {step.state + 1}/{model.states}, grip {grip:.2f} → {step.grip:.2f} V, t {t:.1f}/{model.duration:.1f} s"
            if t >= model.duration:
                arm.stop()
                hand.stop()
                return (f"reproduced `{p.model}` in {t:.1f} s ({model.states} states): grip error "
                        f"{self.metrics.get('grip_error_rms', float('nan')):.2f} V rms while held, peak {peak:.2f} V")
            yield None

    def _model(self) -> HmmGmr:
        p = self.params
        setup = self.ctx.cell.hand
        files = {} if setup is None else setup.motion_models
        if p.model not in files:
            self.fail(f"the cell has no motion model `{p.model}`" + (f" (it has {', '.join(files)})" if files else " (it has none)"))
        try:
            return HmmGmr(read_hmm_file(Path(files[p.model])), inputs=p.inputs, outputs=REGRESSED)
        except (SpecError, ValueError) as exc:
            self.fail(f"motion model `{p.model}`: {exc}")

    def _report(self, hand: str, alpha: np.ndarray, state: int) -> None:
        self.ctx.memory.report(phase_topic(hand, "motion"), "tactree_msgs/HmmPosterior", f"{hand}_motion", {
            "model": self.params.model, "states": [f"s{j + 1}" for j in range(len(alpha))],
            "probabilities": [float(a) for a in alpha], "most_likely": state})


def _figures(errors: list[float], peak: float) -> dict[str, float]:
    out = {"peak_grip": peak}
    if errors:
        e = np.asarray(errors)
        out.update({"grip_error_rms": float(np.sqrt(np.mean(e**2))), "grip_error_mean": float(e.mean())})
    return out
