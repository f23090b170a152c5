"""Built-in conditions (guards) on perceived signals.

Each condition reads the backend's sensors, compares with its threshold and
returns a :class:`~tactree.registry.GuardResult` holding the value it saw, so
a failure names itself and its value ("tactile_indicator_above: 0.05 mm <
0.20 mm").
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from tactree.context import RunContext
from tactree.perception.tactile_indicator import indicator_norm
from tactree.registry import ConditionInfo, GuardResult
from tactree.trees.telemetry import finger_topic, proximity_topic, tactile_topic, wrench_topic
from tactree.trees.units import Force, LengthMM

__all__ = ["CONDITIONS"]

ArmName = Literal["left", "right"]


class _Params(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class TactileIndicatorAbove(_Params):
    gripper: ArmName = Field("left", description="gripper whose sensorized finger is read")
    threshold: Annotated[LengthMM, Field(gt=0, description="‖I_c‖ threshold (bare numbers in mm)")] = 0.2e-3


def tactile_indicator_above(p: TactileIndicatorAbove, ctx: RunContext) -> GuardResult:
    value = indicator_norm(ctx.backend.grippers[p.gripper].tactile())
    ok = value >= p.threshold
    rel = "≥" if ok else "<"
    return GuardResult(ok, value, p.threshold, f"indicator {value * 1e3:.2f} mm {rel} {p.threshold * 1e3:.2f} mm")


class WirePresent(_Params):
    gripper: ArmName = Field("left", description="gripper whose fingertip proximity sensor is read")
    max_distance: Annotated[LengthMM, Field(gt=0, description="farthest reading that counts as a wire")] = 10e-3


def wire_present(p: WirePresent, ctx: RunContext) -> GuardResult:
    distance = ctx.backend.grippers[p.gripper].proximity()
    if distance is None:
        return GuardResult(False, None, p.max_distance, "proximity: nothing in range")
    ok = distance <= p.max_distance
    rel = "≤" if ok else ">"
    return GuardResult(ok, distance, p.max_distance, f"proximity {distance * 1e3:.1f} mm {rel} {p.max_distance * 1e3:.1f} mm")


class ForceBelow(_Params):
    arm: ArmName = Field("left", description="arm whose wrist F/T sensor is read")
    limit: Annotated[Force, Field(gt=0, description="largest admissible force norm")] = 28.0


def force_below(p: ForceBelow, ctx: RunContext) -> GuardResult:
    value = ctx.backend.arms[p.arm].wrench().force_norm
    ok = value < p.limit
    rel = "<" if ok else "≥"
    return GuardResult(ok, value, p.limit, f"force {value:.1f} N {rel} {p.limit:.1f} N")


class Grasped(_Params):
    gripper: ArmName = Field("left", description="gripper to check")
    min_width: Annotated[LengthMM, Field(ge=0, description="opening below which the fingers closed on nothing")] = 0.5e-3


def grasped(p: Grasped, ctx: RunContext) -> GuardResult:
    width = ctx.backend.grippers[p.gripper].width()
    ok = width > p.min_width
    rel = ">" if ok else "≤"
    return GuardResult(ok, width, p.min_width, f"gripper width {width * 1e3:.1f} mm {rel} {p.min_width * 1e3:.1f} mm")


CONDITIONS = [
    ConditionInfo("tactile_indicator_above", TactileIndicatorAbove, tactile_indicator_above,  # type: ignore[arg-type]
                  "‖I_c‖ of the sensorized finger (Eq. 3.1–3.2) is at least `threshold`",
                  watches=(tactile_topic("{gripper}") + ".indicator",)),
    ConditionInfo("wire_present", WirePresent, wire_present,  # type: ignore[arg-type]
                  "the fingertip proximity sensor sees something within `max_distance`",
                  watches=(proximity_topic("{gripper}") + ".range",)),
    ConditionInfo("force_below", ForceBelow, force_below,  # type: ignore[arg-type]
                  "the wrist force norm is below `limit` (slip at ≈ 28 N, Fig. 3.4)",
                  watches=(wrench_topic("{arm}") + ".force.norm",)),
    ConditionInfo("grasped", Grasped, grasped,  # type: ignore[arg-type]
                  "the gripper closed on something (width above `min_width`)",
                  watches=tuple(finger_topic("{gripper}") + f".position.{{gripper}}_finger_{side}" for side in ("left", "right"))),
]
