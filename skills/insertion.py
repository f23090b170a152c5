"""The guarded snap-fit insertion shared by PC and its search recovery (§3.3.3–3.3.4, §3.4.1–3.4.2).

With the connector held above its holder, the arm pushes along the holder's
insertion axis at constant speed while the tactile indicator ‖I_c‖ (Eq.
3.1–3.2, rest taken once the held connector is still) is watched. The
indicator rises when the housing meets resistance — the tabs giving way and
the seat, but also a holder edge the housing landed on when the holder is
not where the CAD says (the first failure mode of §3.4.2). A rise well
short of the seat depth is such a landing and fails at once. A rise near it
still does not prove locking. The fingers let go for a moment (held by
the stiff arm, a latch plate still on the tab ridges stays there; free, the
tabs snap it home, as they do when the thesis's procedure releases it),
take it again, and a short *pull test* lifts it by ``pull_test`` while
watching the wrist force along the axis: latched tabs hold it and the
tension grows past ``pull_force``; a housing lying on an edge comes up
freely. The tension counts from the unloaded wrist, not from the force
before the lift: a housing jammed short of its seat is still pressed into
it by the arm, and relieving that push reads like a pull (it let jammed
housings pass as latched). Both numbers are reported in the reason either
way.

With ``compliance`` > 0 the push is compliant: re-planned every tick, it
goes on along the axis at ``speed`` and sideways by ``compliance`` times the
side force on the wrist (at most 2.5 mm), so a chamfer or a ramp that the
housing meets off-centre steers it into the pocket instead of jamming it
against a stiff arm (the uncertainty-aware insertion asked for in the
thesis's conclusion). Zero keeps the thesis's stiff, straight push.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactree.backend import Arm, Command, Pose
from tactree.errors import SkillFailure
from tactree.skills.base import Program, SkillBehaviour

__all__ = ["RELEASE_GAP", "InsertionLimits", "insert_at", "insertion_frames"]

SETTLE = 0.2
"""Wait before the pad's rest position is taken, so the carried branch stops swinging [s]."""
REST_FRAMES = 5
"""Ticks of taxel frames averaged into the rest position."""
DEBOUNCE = 0.06
"""How long the indicator must stay above its threshold to count, so one noisy frame does not end the insertion [s]."""
EARLY_RISE = 4e-3
"""An indicator rise this far short of the seat means the housing landed on the holder, not in it [m]."""
RELEASE_GAP = 0.004
"""How much wider than the connector the fingers open to let go of it before the pull test [m]."""
RELEASE_SPEED = 0.05
"""Finger speed of the release and re-grasp before the pull test [m/s]."""
PULL_SPEED = 0.004
"""Lift speed of the pull test [m/s]."""
COMPLY_HORIZON = 0.04
"""How far ahead in time each step of a compliant push reaches (it is re-planned every tick) [s]."""
COMPLY_LIMIT = 0.0025
"""Largest sideways give of a compliant push [m] (about the holders' lead-in plus a wall)."""


@dataclass(frozen=True)
class InsertionLimits:
    """What ends one insertion attempt (all SI)."""

    speed: float
    indicator_threshold: float
    max_travel: float
    slip_force: float
    seat_depth: float
    """Travel from the insertion start to the locked pose (the holder's ``seat_depth``)."""
    release_width: float
    """Opening that lets go of the connector between the rise and the pull test [m]."""
    grip_force: float
    verify: bool
    """Check the landing depth and pull-test after the rise; off, the indicator alone decides (the thesis procedure)."""
    pull_test: float
    pull_force: float
    compliance: float = 0.0
    """Sideways give of the arm per newton of side force on the wrist while pushing [m/N] (0: stiff)."""


def insertion_frames(holder_pose: Pose, axis: np.ndarray, grasp_height: float, seat_depth: float) -> tuple[Pose, Pose]:
    """(TCP pose at the locked connector, TCP pose where the insertion starts) for a connector held ``grasp_height`` above its centre."""
    locked = holder_pose.offset(tuple(-axis * grasp_height))
    return locked, locked.offset(tuple(-axis * seat_depth))


def insert_at(node: SkillBehaviour, arm: Arm, gripper: str, start: Pose, axis: np.ndarray, limits: InsertionLimits) -> Program:
    """From ``start`` (the arm already there), push along ``axis`` until ``gripper``'s indicator rises, then pull-test.

    The indicator is the run's shared :class:`~tactree.perception.tactile_indicator.ContactIndicator`,
    tared here, so the logged ``tactile.indicator`` is the value this insertion acts on.

    Returns a sentence with the indicator, travel and pull force on success; raises
    :class:`SkillFailure` with the values seen on each way of failing.
    """
    yield node.sleep(SETTLE)
    perception = node.ctx.perception
    for _ in range(REST_FRAMES):
        perception.indicator(gripper)
        yield None
    perception.indicator(gripper).tare(frames=REST_FRAMES)  # the rest position of Eq. 3.1, averaged over the frames
    begin = np.asarray(arm.pose().p_world)
    insertion = node.send(arm.move_linear(tuple(axis), limits.speed, limits.max_travel))
    peak = value = travel = 0.0
    above_since: float | None = None
    while True:
        travel = float(np.dot(np.asarray(arm.pose().p_world) - begin, axis))
        if limits.compliance > 0 and travel < limits.max_travel:
            insertion.cancel()
            insertion = node.send(_compliant_step(arm, begin, axis, travel, limits))
        value = perception.indicator(gripper).value
        force = arm.wrench().force_norm
        if value >= limits.indicator_threshold:
            above_since = node.ctx.now() if above_since is None else above_since
            if node.ctx.now() - above_since >= DEBOUNCE - 1e-9:
                insertion.cancel()
                break
        else:
            above_since = None
            peak = max(peak, value)
        if force >= limits.slip_force:
            insertion.cancel()
            raise SkillFailure(f"force {force:.1f} N reached the slip limit {limits.slip_force:.1f} N after {travel * 1e3:.1f} mm")
        if travel >= limits.max_travel or (limits.compliance == 0 and insertion.done):
            raise SkillFailure(f"indicator {peak * 1e3:.2f} mm < {limits.indicator_threshold * 1e3:.2f} mm after {travel * 1e3:.1f} mm travel")
        yield None
    seen = f"indicator {value * 1e3:.2f} mm after {travel * 1e3:.1f} mm"
    if not limits.verify:
        return seen
    if travel < limits.seat_depth - EARLY_RISE:
        # Pushing on into a hard stop would only squeeze the housing out of position between the fingers.
        raise SkillFailure(f"landed on the holder: {seen} of the {limits.seat_depth * 1e3:.1f} mm to the seat")
    # Let go so the tabs can snap the housing home (held by the stiff arm, a plate still on the tab ridges stays
    # there), then take it again for the pull test.
    hand = node.ctx.backend.grippers[gripper]
    yield hand.move(limits.release_width, RELEASE_SPEED, limits.grip_force)
    yield node.sleep(SETTLE)
    yield hand.move(0.0, RELEASE_SPEED, limits.grip_force)
    yield node.sleep(SETTLE)
    # Tension counts from the unloaded wrist (tared empty; a hanging part only adds its weight): a housing the arm
    # still presses into a hard stop pushes the tool back, and relieving that push at the start of the lift is no
    # tension (it made housings jammed on a tab pass the test).
    seated = max(0.0, float(np.dot(arm.wrench().force, axis)))
    pull = node.send(arm.move_linear(tuple(-axis), PULL_SPEED, limits.pull_test))
    held = 0.0
    while True:
        # tension: the held connector pulling the tool back along the insertion axis, from where it rested seated
        held = max(held, float(np.dot(arm.wrench().force, axis)) - seated)
        if held >= limits.pull_force:
            pull.cancel()
            return f"{seen}, latched: pull test {held:.1f} N"
        if pull.done:
            raise SkillFailure(f"not latched: pull test {held:.1f} N < {limits.pull_force:.1f} N over {limits.pull_test * 1e3:.1f} mm ({seen})")
        yield None


def _compliant_step(arm: Arm, begin: np.ndarray, axis: np.ndarray, travel: float, limits: InsertionLimits) -> Command:
    """The next stretch of a compliant push: on along ``axis`` at ``limits.speed`` for :data:`COMPLY_HORIZON`, and
    sideways to where the side force on the wrist says the housing wants to go (``compliance`` × force, at most
    :data:`COMPLY_LIMIT`), so a chamfer or a tab ramp that meets it guides it in instead of jamming it against a
    stiff arm."""
    here = np.asarray(arm.pose().p_world)
    force = np.asarray(arm.wrench().force)
    side = force - np.dot(force, axis) * axis
    give = np.clip(limits.compliance * side, -COMPLY_LIMIT, COMPLY_LIMIT)
    goal = begin + axis * min(travel + limits.speed * COMPLY_HORIZON, limits.max_travel) + give
    step = goal - here
    length = float(np.linalg.norm(step))
    if length < 1e-7:
        return arm.move_linear(tuple(axis), limits.speed, 1e-7)
    return arm.move_linear(tuple(step / length), length / COMPLY_HORIZON, length)
