"""The grasp types of the reach-to-grasp data sets of thesis §7.4.1, each an object and how the hand closes on it.

* **UB-Hand-IV-like hand: 31 types** after the GRASP taxonomy (Feix et al., "The GRASP Taxonomy of Human Grasp
  Types", IEEE THMS 2016), which Ficuciello et al. (2014) sampled for the UB Hand IV. The taxonomy has 33; the
  "distal type" (scissors) and the "tripod variation" are left out, as a 15-DoF hand without a thumb-index roll makes
  them the same as "writing tripod". The indices are therefore ours (1–31, in the taxonomy's order), not the
  thesis's: its pose 14 is a spherical grasp, ours is the tripod.
* **AR10: the 10 coffee-preparation grasps** (Fig. 7.4 names the moka funnel, the jar lid and the coffee spoon; the
  other seven are the objects a moka coffee takes, chosen by us). The AR10 closes its fingers in parallel planes, so
  its grasps differ by the object's size and depth and by which fingers close.

Each type gives the object (:class:`~tactree.sim.grasp_rig.GraspObject`, sizes chosen as everyday objects), the
preshape at maximum aperture, and the set-points the closing drives toward; the servos stall where the fingers meet
the object, and that contact posture, squeezed a little further (:data:`SQUEEZE`), is the final posture of the type.
"""

from __future__ import annotations

from dataclasses import dataclass

from tactree.sim.grasp_rig import HAND_JOINTS, GraspObject, RigHand
from tactree.sim.hands import AR10_GRASP_POINT

__all__ = ["GraspType", "GRASP_TYPES", "SQUEEZE", "grasp_type"]

SQUEEZE: dict[str, float] = {"ubhand": 0.15, "ar10": 0.5}
"""How far past contact a person's glove closes a finger that met the object [rad]: what makes the grip hold. The
AR10's servos are soft (0.2 N·m/rad), so its set-points go further past contact for a grip of about a newton."""
_ACROSS = (0.7071, 0.7071, 0.0, 0.0)
"""A cylinder's axis along the palm's y (across the palm)."""
_ALONG = (0.7071, 0.0, 0.7071, 0.0)
"""A cylinder's axis along the palm's x (along the fingers)."""
_FINGERS = ("index", "middle", "ring", "little")


@dataclass(frozen=True)
class GraspType:
    """One grasp type: its name, its object, and its preshape and closing set-points [rad] per actuated joint."""

    index: int
    name: str
    obj: GraspObject
    preshape: tuple[float, ...]
    targets: tuple[float, ...]


def _ub(index: int, name: str, obj: GraspObject, fingers: tuple[str, ...], *, flex: tuple[float, float] = (1.5, 1.7),
        spread: float = 0.0, thumb: tuple[float, float, float] | None = (1.2, 0.4, 1.2), rest: str = "tuck",
        abd: dict[str, float] | None = None) -> GraspType:
    """A UB-hand type: ``fingers`` close to ``flex`` (MCP, PIP), spread by ``spread`` [rad] (index out, little out
    the other way), the thumb to (opposition, ab/adduction, MCP) or left open (``None``); the other fingers
    ``rest``: tucked into the palm, relaxed, or kept straight."""
    rest_flex = {"tuck": (1.5, 1.7), "relaxed": (0.5, 0.6), "straight": (0.0, 0.0)}[rest]
    spreads = {"index": spread, "middle": spread / 3, "ring": -spread / 3, "little": -spread} | (abd or {})
    q, pre = {}, {}
    thumb_q = thumb if thumb is not None else (0.2, -0.2, 0.1)
    q["thumb/rot"], q["thumb/abd"], q["thumb/mcp"] = thumb_q
    pre["thumb/rot"], pre["thumb/abd"], pre["thumb/mcp"] = 0.6 * thumb_q[0], -0.25, 0.0
    for f in _FINGERS:
        mcp, pip = flex if f in fingers else rest_flex
        q[f"{f}/abd"], q[f"{f}/mcp"], q[f"{f}/pip"] = spreads[f], mcp, pip
        opening = f in fingers or rest == "straight"
        pre[f"{f}/abd"] = 1.3 * spreads[f]
        pre[f"{f}/mcp"], pre[f"{f}/pip"] = (-0.15, 0.05) if opening else (0.5 * mcp, 0.5 * pip)
    joints = HAND_JOINTS["ubhand"]
    return GraspType(index, name, obj, tuple(pre[j] for j in joints), tuple(q[j] for j in joints))


def _sphere(r: float, x: float, z: float, y: float = 0.0, mass: float = 0.1) -> GraspObject:
    return GraspObject("sphere", (r,), (x, y, z), mass=mass)


def _cyl(r: float, half: float, x: float, z: float, y: float = 0.0, quat: tuple[float, ...] = _ACROSS, mass: float = 0.1) -> GraspObject:
    return GraspObject("cylinder", (r, half), (x, y, z), quat=quat, mass=mass)  # type: ignore[arg-type]


def _box(half: tuple[float, float, float], x: float, z: float, y: float = 0.0, mass: float = 0.05) -> GraspObject:
    return GraspObject("box", half, (x, y, z), mass=mass)


_ALL = _FINGERS
_UBHAND: tuple[GraspType, ...] = (
    _ub(1, "large_diameter", _cyl(0.035, 0.07, 0.075, 0.04, mass=0.25), _ALL, flex=(1.3, 1.5)),
    _ub(2, "small_diameter", _cyl(0.012, 0.07, 0.07, 0.016, mass=0.08), _ALL),
    _ub(3, "medium_wrap", _cyl(0.022, 0.07, 0.07, 0.026, mass=0.15), _ALL),
    _ub(4, "adducted_thumb", _cyl(0.018, 0.07, 0.07, 0.022, mass=0.12), _ALL, thumb=(0.3, 0.9, 0.6)),
    _ub(5, "light_tool", _cyl(0.010, 0.08, 0.08, 0.014, mass=0.05), _ALL, thumb=(0.4, 0.8, 0.7)),
    _ub(6, "prismatic_4_finger", _cyl(0.008, 0.045, 0.128, 0.035, mass=0.03), _ALL, flex=(0.9, 0.6), thumb=(1.4, 0.5, 0.8)),
    _ub(7, "prismatic_3_finger", _cyl(0.008, 0.035, 0.128, 0.035, y=0.008, mass=0.03), ("index", "middle", "ring"),
        flex=(0.9, 0.6), thumb=(1.4, 0.5, 0.8)),
    _ub(8, "prismatic_2_finger", _cyl(0.008, 0.025, 0.128, 0.035, y=0.015, mass=0.02), ("index", "middle"),
        flex=(0.9, 0.6), thumb=(1.4, 0.5, 0.8)),
    _ub(9, "palmar_pinch", _box((0.003, 0.012, 0.012), 0.125, 0.045, y=0.027, mass=0.01), ("index",), flex=(0.9, 0.6),
        thumb=(1.4, 0.6, 0.9), rest="relaxed"),
    _ub(10, "power_disk", _cyl(0.04, 0.01, 0.085, 0.022, quat=(1, 0, 0, 0), mass=0.15), _ALL, spread=0.25, flex=(1.2, 1.4)),
    _ub(11, "power_sphere", _sphere(0.035, 0.08, 0.04, mass=0.2), _ALL, spread=0.2, flex=(1.3, 1.5)),
    _ub(12, "precision_disk", _cyl(0.04, 0.008, 0.12, 0.035, quat=(1, 0, 0, 0), mass=0.08), _ALL, spread=0.3, flex=(0.8, 0.8),
        thumb=(1.4, 0.3, 0.8)),
    _ub(13, "precision_sphere", _sphere(0.03, 0.12, 0.04, mass=0.1), _ALL, spread=0.25, flex=(0.9, 0.9), thumb=(1.4, 0.4, 0.8)),
    _ub(14, "tripod", _sphere(0.02, 0.125, 0.035, y=0.012, mass=0.05), ("index", "middle"), flex=(0.9, 0.8), thumb=(1.4, 0.5, 0.8),
        rest="relaxed"),
    _ub(15, "fixed_hook", _cyl(0.012, 0.07, 0.115, 0.02, mass=0.2), _ALL, flex=(0.4, 1.7), thumb=None),
    _ub(16, "lateral", _box((0.012, 0.012, 0.002), 0.12, 0.012, y=0.035, mass=0.01), (), thumb=(0.1, 0.9, 0.9), rest="tuck"),
    _ub(17, "index_finger_extension", _cyl(0.012, 0.06, 0.07, 0.016, quat=_ACROSS, mass=0.08), ("middle", "ring", "little"),
        thumb=(0.6, 0.7, 0.9), rest="straight"),
    _ub(18, "extension_type", _box((0.04, 0.04, 0.005), 0.13, 0.02, mass=0.05), _ALL, flex=(0.6, 0.2), thumb=(1.2, 0.2, 0.5)),
    _ub(19, "writing_tripod", _cyl(0.005, 0.06, 0.12, 0.03, y=0.02, quat=_ALONG, mass=0.01), ("index", "middle"),
        flex=(0.8, 1.0), thumb=(1.3, 0.6, 0.8), rest="relaxed"),
    _ub(20, "parallel_extension", _box((0.004, 0.04, 0.03), 0.13, 0.035, mass=0.03), _ALL, flex=(0.8, 0.1), thumb=(1.4, 0.5, 0.6)),
    _ub(21, "adduction_grip", _cyl(0.006, 0.04, 0.12, 0.0, y=0.018, quat=(1, 0, 0, 0), mass=0.005), (),
        thumb=None, rest="straight", abd={"index": -0.3, "middle": 0.3}),
    _ub(22, "tip_pinch", _sphere(0.01, 0.125, 0.035, y=0.02, mass=0.005), ("index",), flex=(1.0, 1.0), thumb=(1.5, 0.6, 1.0),
        rest="relaxed"),
    _ub(23, "lateral_tripod", _box((0.012, 0.004, 0.012), 0.12, 0.02, y=0.03, mass=0.01), ("middle",), flex=(1.2, 1.2),
        thumb=(0.3, 0.9, 0.9), rest="tuck"),
    _ub(24, "sphere_4_finger", _sphere(0.03, 0.1, 0.04, mass=0.15), _ALL, spread=0.25, flex=(1.1, 1.1)),
    _ub(25, "quadpod", _sphere(0.025, 0.12, 0.04, mass=0.08), ("index", "middle", "ring"), spread=0.2, flex=(0.9, 0.9),
        thumb=(1.4, 0.4, 0.9), rest="relaxed"),
    _ub(26, "sphere_3_finger", _sphere(0.028, 0.1, 0.04, y=0.01, mass=0.12), ("index", "middle", "ring"), spread=0.2,
        flex=(1.1, 1.1), rest="relaxed"),
    _ub(27, "stick", _cyl(0.008, 0.08, 0.12, 0.012, quat=_ACROSS, mass=0.03), ("index", "middle", "ring", "little"), flex=(0.3, 1.6),
        thumb=(0.5, 0.8, 0.6)),
    _ub(28, "palmar", _box((0.03, 0.045, 0.006), 0.08, 0.012, mass=0.05), _ALL, flex=(0.9, 1.3), thumb=(0.5, 0.8, 0.6)),
    _ub(29, "ring", _cyl(0.025, 0.04, 0.11, 0.03, y=0.025, quat=_ALONG, mass=0.08), ("index",), flex=(1.1, 1.4),
        thumb=(1.3, 0.5, 1.1), rest="relaxed"),
    _ub(30, "ventral", _cyl(0.01, 0.07, 0.085, 0.014, quat=_ALONG, mass=0.05), ("middle", "ring", "little"), flex=(1.4, 1.6),
        thumb=(0.8, 0.7, 0.9), rest="straight"),
    _ub(31, "inferior_pincer", _sphere(0.012, 0.13, 0.03, y=0.03, mass=0.01), ("index",), flex=(0.9, 1.2), thumb=(1.2, 0.7, 0.8),
        rest="tuck"),
)


def _ar10(index: int, name: str, obj: GraspObject, fingers: tuple[str, ...], *, flex: tuple[float, float] = (1.4, 1.2),
          tuck: bool = True) -> GraspType:
    """An AR10 type: ``fingers`` close toward ``flex`` (proximal, distal); the others tuck away or stay open."""
    q, pre = [], []
    for f in ("thumb", "index", "middle", "ring", "little"):
        if f in fingers:
            q += list(flex)
            pre += [0.1 * flex[0], 0.05 * flex[1]]
        else:
            q += [1.2, 1.0] if tuck else [0.0, 0.0]
            pre += [0.6, 0.5] if tuck else [0.0, 0.0]
    return GraspType(index, name, obj, tuple(pre), tuple(q))


_UPRIGHT = (1.0, 0.0, 0.0, 0.0)
"""A cylinder's axis along the AR10's fingers: upright under a hand that points down."""
_TRIPOD = ("thumb", "index", "middle")
_ALL_AR10 = ("thumb", "index", "middle", "ring", "little")


def _ar10_at(depth: float) -> tuple[float, float, float]:
    """The object's centre ``depth`` past the grasp point along the fingers [m]."""
    return (AR10_GRASP_POINT[0], AR10_GRASP_POINT[1], AR10_GRASP_POINT[2] + depth)


_AR10: tuple[GraspType, ...] = (
    _ar10(1, "moka_funnel", GraspObject("cylinder", (0.03, 0.012), _ar10_at(0.0), quat=_UPRIGHT, mass=0.04), _TRIPOD),
    _ar10(2, "jar_lid", GraspObject("cylinder", (0.036, 0.01), _ar10_at(0.012), quat=_UPRIGHT, mass=0.03, friction=0.5), _ALL_AR10),
    _ar10(3, "coffee_spoon", GraspObject("box", (0.05, 0.008, 0.003), _ar10_at(-0.01), mass=0.015), _TRIPOD,
          flex=(1.0, 0.8)),
    _ar10(4, "moka_pot", GraspObject("box", (0.034, 0.034, 0.05), _ar10_at(0.01), mass=0.3), _ALL_AR10, flex=(1.2, 1.0)),
    _ar10(5, "coffee_can", GraspObject("cylinder", (0.03, 0.03), _ar10_at(0.0), quat=_UPRIGHT, mass=0.1), _ALL_AR10),
    _ar10(6, "sugar_cube", GraspObject("box", (0.008, 0.008, 0.008), _ar10_at(-0.015), mass=0.005), _TRIPOD,
          flex=(1.0, 0.8)),
    _ar10(7, "cup", GraspObject("cylinder", (0.032, 0.035), _ar10_at(0.005), quat=_UPRIGHT, mass=0.12), _TRIPOD, tuck=False),
    _ar10(8, "cup_handle", GraspObject("box", (0.004, 0.012, 0.02), _ar10_at(-0.01), mass=0.02), _TRIPOD,
          flex=(1.0, 0.8), tuck=False),
    _ar10(9, "water_jug", GraspObject("cylinder", (0.035, 0.04), _ar10_at(-0.005), quat=_UPRIGHT, mass=0.25), _ALL_AR10),
    _ar10(10, "coffee_bag", GraspObject("box", (0.045, 0.02, 0.04), _ar10_at(0.005), mass=0.25), _ALL_AR10),
)

GRASP_TYPES: dict[str, tuple[GraspType, ...]] = {"ubhand": _UBHAND, "ar10": _AR10}
"""The grasp types of each hand, in index order."""


def grasp_type(hand: RigHand, name: str) -> GraspType:
    """The type called ``name`` of ``hand``, or a ``KeyError`` naming the known ones."""
    for g in GRASP_TYPES[hand]:
        if g.name == name:
            return g
    raise KeyError(f"hand `{hand}` has no grasp type `{name}` (it has {', '.join(g.name for g in GRASP_TYPES[hand])})")

