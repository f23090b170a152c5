"""Cell descriptions: the "CAD and component information" of thesis §3.3.7.

A cell file (YAML, ``tactree_cell: 1``) lists the jig board, the connector
types (length ``l``, offset to the first wire ``e``, pitch ``p`` of Eq. 3.5),
the branches with their wires and warehouse slots (Fig. 3.2a), the connector
holders (§3.3.4) and the routing clips (§3.3.5), each with a pose on the
board. Users add a harness variant by writing a new cell file, not Python;
bad files get the same ``file:line:col`` errors as specs.

A hand cell (thesis ch. 5) has a ``hand:`` section instead of the harness's parts: which hand, the simulated
operator at its armband, and the trained phase HMMs (files, one per sensorized finger, for each state count),
which are checked against the hand when the cell is loaded.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

import tactree.task_specs
from tactree.diagnostics import Diagnostics, did_you_mean
from tactree.errors import SpecError
from tactree.faults import SimFaults, check_shift_targets
from tactree.geometry import Pose
from tactree.hmm_file import read_hmm_file
from tactree.modelcheck import StrictModel, validate_located
from tactree.source import Located, load_yaml
from tactree.units import AngleDeg, Force, Length, LengthMM

__all__ = ["PoseSpec", "ConnectorType", "Branch", "Holder", "Clip", "Ros2Names", "ArmMount", "WireModel", "CameraSpec", "StereoSpec", "SimSettings", "PhaseModelSet", "HandObject", "WallSpec", "DrawnSubject", "HandSetup", "PLATE_HEIGHT", "ProgrammerSetup", "JAR_LID_HEIGHT", "JAR_LID_GAP",
           "CordSpec", "Cell", "load_cell", "DEFAULT_CELL", "shipped_cells", "HandKind", "SENSED", "GRIPPER_PAD_TAXELS", "VELOCITY_FORCE_FEATURES", "features_of"]

DEFAULT_CELL = Path(tactree.task_specs.__file__).resolve().parent / "cells" / "harness_3branch.yaml"
"""The thesis's three-branch automotive harness cell (MO6, LU11, LU10)."""


def shipped_cells() -> dict[str, Path]:
    """Cell files that ship with tactree, by the name a spec's ``cell:`` gives them (the file's stem:
    ``harness_3branch`` …)."""
    return {p.stem: p for p in sorted(DEFAULT_CELL.parent.glob("*.yaml"))}

HandKind = Literal["ar10", "gripper"]
SENSED: dict[str, tuple[str, ...]] = {"ar10": ("thumb", "index", "middle"), "gripper": ("left", "right")}
"""The sensorized fingers of each hand, in the order its readings come (ch. 5: the AR10's fingertip force sensors,
the gripper's taxel pads)."""
GRIPPER_PAD_TAXELS = 5
"""Taxels along each side of the parallel gripper's square pad (5 × 5)."""
VELOCITY_FORCE_FEATURES = 2
"""Observation dimension of the ch. 6 velocity–force phase models: O = [v, ‖T‖] of one finger (§6.3.2)."""


def features_of(kind: HandKind) -> int:
    """Tactile channels per sensorized finger: 3 forces (AR10), 25 taxels (gripper)."""
    return 3 if kind == "ar10" else GRIPPER_PAD_TAXELS * GRIPPER_PAD_TAXELS



class PoseSpec(StrictModel):
    """A pose on the board: ``xyz`` [m] and ``rpy`` (bare numbers in degrees)."""

    xyz: Annotated[list[Length], Field(min_length=3, max_length=3)]
    rpy: Annotated[list[AngleDeg], Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.0]

    def pose(self) -> Pose:
        return Pose(tuple(self.xyz), tuple(self.rpy))  # type: ignore[arg-type]


PLATE_HEIGHT = 0.0035
"""Height of the latch plate at the bottom of every connector housing, the part the holder's tabs hook over [m]."""


class ConnectorType(StrictModel):
    """Geometry of a connector housing (Eq. 3.5 symbols in brackets).

    The housing stands on its holder with its length ``l`` vertical; wire ``k``
    (k = 0, 1, …) leaves its back face (+x) at height −l/2 + e + p·k above the
    housing centre, so the wires lie one above the other as Eq. 3.5 counts them.
    """

    poles: Annotated[int, Field(ge=1, le=64)]
    length: Annotated[Length, Field(gt=0, description="housing length along the wire axis [l]")]
    first_wire_offset: Annotated[Length, Field(ge=0, description="offset to the first wire [e]")]
    pitch: Annotated[Length, Field(gt=0, description="wire pitch [p]")]
    width: Annotated[Length, Field(gt=0, description="housing width between the gripper fingers")] = 0.012
    depth: Annotated[Length, Field(gt=0, description="housing depth from front to the wire exit face")] = 0.014
    mass: Annotated[float, Field(gt=0, le=1.0, description="housing mass [kg]")] = 0.012
    grasp_height: Annotated[Length, Field(description="height of the finger-pad centre above the housing centre when held")] = 0.008

    def housing(self) -> tuple[np.ndarray, np.ndarray]:
        """The housing's box above its latch plate in the connector's frame (z up the length, x toward the wire exit):
        its centre and half sizes [m]."""
        return np.array([0.0, 0.0, PLATE_HEIGHT / 2]), np.array([self.depth / 2, self.width / 2, (self.length - PLATE_HEIGHT) / 2])

    def exit_heights(self, wires: int) -> np.ndarray:
        """Heights of the first ``wires`` wire exits above the housing centre, counted from its top face (the gripper's
        side): l/2 − e − p·k, so the n top wires lie above the depth P_g = −0.5·l + e + p·n of Eq. 3.5 below the centre."""
        return 0.5 * self.length - self.first_wire_offset - self.pitch * np.arange(wires)


class Branch(StrictModel):
    """A harness branch: a connector with its wires, hung in the warehouse."""

    connector_type: str
    wires: Annotated[int, Field(ge=1, le=64)]
    wire_length: Annotated[Length, Field(gt=0)]
    warehouse: PoseSpec


class Holder(StrictModel):
    """A snap-fit connector holder on the board (§3.3.4).

    ``pose`` is where the connector's centre sits once locked.
    """

    branch: str
    pose: PoseSpec
    insertion_axis: Annotated[list[float], Field(min_length=3, max_length=3)] = [0.0, 0.0, -1.0]
    seat_depth: Annotated[Length, Field(gt=0, description="how far above its locked pose the insertion starts")] = 0.008
    tab_force: Annotated[Force, Field(gt=0, le=100, description="force bending one snap-fit tab by its travel (Eq. 3.3)")] = 10.6

    def axis(self) -> np.ndarray:
        """Unit insertion direction in the world."""
        axis = np.asarray(self.insertion_axis, dtype=float)
        return axis / np.linalg.norm(axis)


class Clip(StrictModel):
    """A routing clip with a V-shaped entry (§3.3.5).

    ``branch`` is the branch whose route the harness design runs through the clip: a campaign's ground truth counts
    the clip as assembled only when it holds every wire of that branch (an empty clip on a route included).
    """

    pose: PoseSpec
    branch: str | None = None


class Board(StrictModel):
    size: Annotated[list[Length], Field(min_length=2, max_length=2)]
    height: Length = 0.0


class Ros2Names(StrictModel):
    """Where this arm's drivers are on ROS 2 (the ``ros2`` backend and ``tactree serve``): names relative to
    ``namespace`` unless they start with ``/``. The defaults are ``ur_robot_driver``'s controllers and F/T broadcaster,
    a ``gripper_controllers`` gripper, and tactree's own sensor and tool topics, so pointing a tree at a real cell is
    a matter of this block."""

    namespace: str | None = Field(None, description="the arm driver's namespace [default: the arm's name]")
    joint_prefix: str | None = Field(None, description="prefix of the UR joint names (the driver's tf_prefix) [default: `ARM_`]")
    trajectory_action: str = "scaled_joint_trajectory_controller/follow_joint_trajectory"
    controller_state: str = "scaled_joint_trajectory_controller/controller_state"
    joint_states: str = "joint_states"
    wrench: str = "force_torque_sensor_broadcaster/wrench"
    tcp_pose: str = Field("tcp_pose_broadcaster/pose", description="the TCP's pose in the world frame (set the robot's TCP to the "
                          "tool's: the gripper's pad centre, the taping gun's mouth)")
    gripper_action: str = "gripper_controller/gripper_cmd"
    tactile: str = "tactile"
    proximity: str = "tof"
    tool_action: str = "taping_gun/cycle"


class ArmMount(StrictModel):
    """One UR5e of the cell: where its base stands, its home joint angles and what it carries (§3.2)."""

    base: PoseSpec
    home: Annotated[list[AngleDeg], Field(min_length=6, max_length=6, description="home joint angles (bare deg)")]
    tool: Literal["gripper", "taping_gun"]
    ros2: Ros2Names = Ros2Names()


class WireModel(StrictModel):
    """A wire as a deformable linear object: a chain of capsules joined by elastic ball joints."""

    radius: Annotated[Length, Field(gt=0, le=0.01)] = 0.0012
    segment_length: Annotated[Length, Field(gt=0.002, le=0.1)] = 0.025
    bend_stiffness: Annotated[float, Field(gt=0, description="joint stiffness between two segments of segment_length [N·m/rad]; "
                                                              "times segment_length it is the wire's EI")] = 0.004
    damping: Annotated[float, Field(ge=0, description="joint damping [N·m·s/rad]")] = 0.0005
    mass_per_length: Annotated[float, Field(gt=0, description="[kg/m]")] = 0.024
    friction: Annotated[float, Field(gt=0, le=3)] = 0.5


class InspectionCaptureSpec(StrictModel):
    """The depth camera's full sensor, for inspection captures (§3.3.8): a Zivid One+ Medium's 1920 × 1200 px over
    its 780 × 490 mm field at 1 m (vertical field 2·atan(0.245) = 27.5°), so 0.49 mm per pixel at a board 1.2 m
    below; point precision 60 µm (1σ along the ray) at 1 m, growing with the square of the distance as a
    structured-light camera's does. Zivid's datasheet figures as we know them (the datasheet itself could not be
    fetched from the build machine); rendered only when a node asks for a capture."""

    width: Annotated[int, Field(ge=16, le=4096)] = 1920
    height: Annotated[int, Field(ge=16, le=4096)] = 1200
    fovy: Annotated[AngleDeg, Field(gt=0, lt=3.1)] = 0.48
    precision: Annotated[LengthMM, Field(ge=0, le=5e-3, description="depth noise (1σ) at 1 m; it grows with distance²")] = 60e-6


class CameraSpec(StrictModel):
    """The depth camera over the board (Zivid-like, §3.3.8), looking straight down from ``xyz``: a coarse stream
    (``width`` × ``height``) that the log and the viewer sample, and full-resolution ``inspection`` captures."""

    xyz: Annotated[list[Length], Field(min_length=3, max_length=3)] = [0.0, 0.0, 1.2]
    width: Annotated[int, Field(ge=16, le=2048)] = 320
    height: Annotated[int, Field(ge=16, le=2048)] = 240
    fovy: Annotated[AngleDeg, Field(gt=0, lt=3.1)] = 0.785
    max_range: Annotated[Length, Field(gt=0)] = 2.0
    inspection: InspectionCaptureSpec = InspectionCaptureSpec()


class StereoSpec(StrictModel):
    """The stereo pair near the end effector (thesis §4.2.2, Fig. 4.2): two cameras on the gripper of ``arm``, one
    above the other, ``baseline`` apart along the tool's axis either side of ``centre``, converging on ``look_at``.
    Both are in the tool frame: origin the tool centre point (between the finger pads), z out of the tool, y the
    fingers' closing direction; a housing held at a grasp height h has its centre at (0, 0, h). Both cameras see the
    front face of the part held between the fingers, with the fingers beside it. The thesis names "two
    high-resolution cameras configured in a converging geometry" and no figures: the defaults are ours, a compact
    pair on a bracket 4 cm in front of the fingers, 4 cm apart, 5–7 cm from a held housing, 1280 × 960 px over 50°
    (≈ 0.06 mm a pixel there), with 2 grey levels of sensor noise. At 640 × 480 the housing's position comes out as
    well but its rotation 2–3° off (docs/notes/hitl_programming.md)."""

    arm: Literal["left", "right"] = "left"
    centre: Annotated[list[Length], Field(min_length=3, max_length=3)] = [-0.04, 0.0, -0.028]
    look_at: Annotated[list[Length], Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.017]
    baseline: Annotated[Length, Field(gt=0, le=0.3)] = 0.04
    width: Annotated[int, Field(ge=16, le=4096)] = 1280
    height: Annotated[int, Field(ge=16, le=4096)] = 960
    fovy: Annotated[AngleDeg, Field(gt=0, lt=3.1)] = 0.873
    noise: Annotated[float, Field(ge=0, le=50, description="σ of the images' sensor noise [8-bit grey levels]")] = 2.0


class SimSettings(StrictModel):
    """Physics settings of the MuJoCo cell; ``fidelity`` picks a preset (see :mod:`tactree.sim.scene`)."""

    timestep: Annotated[float, Field(gt=0, le=0.01)] = 0.002
    fidelity: Literal["fast", "high"] = "fast"


class PhaseModelSet(StrictModel):
    """One trained phase model per sensorized finger, all with ``states`` states, observing ``observation``."""

    states: Annotated[int, Field(ge=1, le=12)]
    observation: Literal["tactile", "velocity_force"] = Field("tactile", description="the tactile readings (ch. 5) or the "
                                                              "velocity–force plane [v, ‖T‖] (ch. 6)")
    files: list[str] = Field(description="one phase-model file per sensorized finger, in the hand's finger order, relative to the cell file")

    def features(self, kind: HandKind) -> int:
        """The observation dimension these models take on hand ``kind``."""
        return VELOCITY_FORCE_FEATURES if self.observation == "velocity_force" else features_of(kind)


JAR_LID_HEIGHT = 0.02
"""Height of a jar's screw lid [m]; it sits on the jar's rim with :data:`JAR_LID_GAP` to spare."""
JAR_LID_GAP = 0.0005
NECK_GRASP = 0.025
"""How far under a bottle's or glass's rim the hand grasps it [m]."""


class HandObject(StrictModel):
    """An object on the table of a ``wearable`` hand cell: the pick-and-place's cubes, cylinders and spheres (thesis
    §5.4), the recipe's jar, bottle and glass (§5.4, §6.3.4). Its shape, size and mass, where it stands and where it
    is to be put down. A cylinder stands as tall as it is wide; a jar is fixed to the table and its lid is what the
    hand grasps."""

    shape: Literal["cube", "cylinder", "sphere", "jar", "bottle", "glass"]
    size: Annotated[Length, Field(gt=0.01, le=0.08, description="edge (cube) or diameter (the others)")]
    height: Annotated[Length | None, Field(gt=0.01, le=0.3, description="height of a jar, bottle or glass")] = None
    mass: Annotated[float, Field(gt=0, le=1.0, description="mass [kg] (a jar's: its lid's)")]
    friction: Annotated[float | None, Field(gt=0, le=2, description="the surface's friction, which then decides its "
                                            "contacts (a slippery lid); default: the fingertips' rubber decides")] = None
    crumple: Annotated[Force | None, Field(gt=0, description="a bottle's or glass's wall dents under a fingertip pressing "
                                           "harder than this")] = None
    thread: Annotated[float | None, Field(gt=0, le=1, description="breakaway torque of a jar's lid [N·m]")] = None
    at: Annotated[list[Length], Field(min_length=2, max_length=2, description="where it stands on the table (x, y)")]
    place: Annotated[list[Length], Field(min_length=2, max_length=2, description="where it is to be put down (x, y)")]

    @model_validator(mode="after")
    def _complete(self) -> HandObject:
        needs = {"jar": ("height", "thread"), "bottle": ("height", "crumple"), "glass": ("height", "crumple")}.get(self.shape, ())
        missing = [f for f in needs if getattr(self, f) is None]
        if missing:
            raise ValueError(f"a {self.shape} needs {' and '.join(f'`{m}`' for m in missing)}")
        return self

    @property
    def grasp_height(self) -> float:
        """Height over the table of where the hand grasps it at rest [m]: its centre; a jar's lid's; a bottle or a
        glass :data:`NECK_GRASP` under its rim, where fingers reaching down over it close without sliding along it."""
        if self.shape == "jar":
            return float(self.height) + JAR_LID_GAP + JAR_LID_HEIGHT / 2  # type: ignore[arg-type]
        if self.shape in ("bottle", "glass"):
            return float(self.height) - NECK_GRASP  # type: ignore[arg-type]
        return self.size / 2


class WallSpec(StrictModel):
    """A wall across the table the hand must carry objects over (the 10 cm cardboard wall of §5.4)."""

    x: Length = Field(0.0, description="where it stands along the table's x; objects start on its −x side")
    height: Annotated[Length, Field(gt=0, le=0.3)] = 0.10
    thickness: Annotated[Length, Field(gt=0, le=0.05)] = 0.005


class DrawnSubject(StrictModel):
    """Which simulated person of a drawn population a cell's operator is: the grasping cells' (``hand:``) or a
    programming session's (``programmer:``)."""

    subject: Annotated[int, Field(ge=0)] | Literal["per_trial"] = Field(0, description="the simulated operator: index among the "
                                                                       "`subjects` drawn from `subjects_seed`, or `per_trial`: the run's seed modulo subjects")
    subjects: Annotated[int, Field(ge=1)] = 10
    subjects_seed: int = 0

    @model_validator(mode="after")
    def _known_subject(self) -> DrawnSubject:
        if self.subject != "per_trial" and self.subject >= self.subjects:
            raise ValueError(f"subject {self.subject} is not one of the {self.subjects} subjects (0–{self.subjects - 1})")
        return self

    def subject_for(self, seed: int) -> int:
        """The index of the run's simulated operator."""
        return seed % self.subjects if self.subject == "per_trial" else self.subject


class HandSetup(DrawnSubject):
    """The hand of a hand cell, its operator and its trained phase models."""

    kind: HandKind = Field(description="the AR10-like hand with a hung ball, or the parallel gripper with a cylinder")
    phase_models: list[PhaseModelSet] = []
    emg_dropouts: list[tuple[float, float]] = Field(default_factory=list, description="run-time windows [start, end] (s) "
                                                    "in which the armband's stream is out (a fault to test against)")
    mount: Literal["fixed", "panda", "wearable"] = Field("fixed", description="`fixed`: the hand on a frame with its hung "
                                                         "object (§5.4.1); `panda`: the gripper on a Panda-like arm over a table "
                                                         "with a block (§6.3.5); `wearable`: the AR10 on the wearer's forearm "
                                                         "over a table with `objects` (§5.4)")
    workpiece: Literal["block", "thin_block"] = Field("block", description="the block on the table of a `panda` mount: the "
                                                      "demonstrations' or the thinner one (Fig. 6.9)")
    motion_models: dict[str, str] = Field(default_factory=dict, description="motion models learned from demonstrations "
                                          "(`tactree teach`), by name, each a file relative to the cell file")
    objects: dict[str, HandObject] = Field(default_factory=dict, description="the free objects on a `wearable` mount's table")
    wall: WallSpec | None = Field(None, description="a wall across a `wearable` mount's table")
    home: Annotated[list[Length], Field(min_length=3, max_length=3, description="where a `wearable` mount's wearer holds the "
                                        "hand's grasp point at rest (x, y, z)")] = [-0.45, 0.0, 0.25]

    @model_validator(mode="after")
    def _fitting_mount(self) -> HandSetup:
        if self.mount == "panda" and self.kind != "gripper":
            raise ValueError("the Panda carries the parallel gripper: a `panda` mount needs kind `gripper`")
        if self.mount == "wearable" and self.kind != "ar10":
            raise ValueError("the wearable support carries the AR10: a `wearable` mount needs kind `ar10`")
        if self.mount == "wearable" and not self.objects:
            raise ValueError("a `wearable` mount needs `objects` on its table")
        if self.mount != "wearable" and (self.objects or self.wall is not None):
            raise ValueError("`objects` and `wall` belong to a `wearable` mount")
        return self

    def models_for(self, states: int, observation: str = "tactile") -> list[str] | None:
        """The files of the ``states``-state models on ``observation``, or ``None``."""
        return next((m.files for m in self.phase_models if m.states == states and m.observation == observation), None)


class ProgrammerSetup(DrawnSubject):
    """The operator of a human-in-the-loop programming session (thesis ch. 4): an sEMG bracelet on each forearm and a
    vibrotactile motor. In simulation a drawn subject (:mod:`tactree.sim.programming_operator`) wears them and is
    asked to program ``goal``; a real cell's operator reads the instruction instead."""

    arm: Literal["left", "right"] = Field("left", description="the arm the session programs")
    goal: str = Field(description="the branch whose connector the operator is asked to pick and bring to its holder")
    don_again: list[Annotated[float, Field(ge=0)]] = Field(default_factory=list, description="run times [s] at which the "
                                                           "simulated operator takes the control bracelet off and on again (electrode shift)")
    don_again_rotation: AngleDeg | None = Field(None, description="how far the control bracelet turns each time it is "
                                                "donned again, either way at random (default: up to the subject's own 10–25°)")
    drop_channel: list[tuple[Annotated[float, Field(ge=0)], Annotated[int, Field(ge=0, le=7)]]] = Field(
        default_factory=list, description="[run time (s), channel]: the control bracelet's electrode lifts off the skin")
    retrain_in: list[Literal["picking", "trajectory"]] = Field(default_factory=list, description="operative states in which "
                                                               "the simulated operator asks for retraining once (co-contracts on purpose), "
                                                               "whatever the decoders do, as the state begins and before any command there")


class CordSpec(StrictModel):
    """An elastic cord of a cord cell (thesis §2.3): its fixed end and its stiffness; the other end hooks on the
    arm's flange (``attach_cords``)."""

    anchor: Annotated[list[Length], Field(min_length=3, max_length=3, description="the fixed end [m], in the arm's base frame")]
    stiffness: Annotated[float, Field(gt=0, le=10000, description="spring constant K [N/m]")]


class Cell(StrictModel):
    """A validated cell description: a harness cell (board, connectors, branches, holders, clips) or a hand cell."""

    tactree_cell: Literal[1]
    name: str
    board: Board | None = None
    connector_types: dict[str, ConnectorType] = {}
    branches: dict[str, Branch] = {}
    holders: dict[str, Holder] = {}
    clips: dict[str, Clip] = {}
    hand: HandSetup | None = None
    programmer: ProgrammerSetup | None = Field(None, description="the operator of a human-in-the-loop programming session "
                                               "(thesis ch. 4) on a harness cell")
    cords: dict[str, CordSpec] = Field(default_factory=dict, description="elastic cords by name: a cord cell (one UR5e at "
                                       "the origin, thesis ch. 2)")
    arms: dict[str, ArmMount] = {}
    wire: WireModel = WireModel()
    camera: CameraSpec = CameraSpec()
    stereo: StereoSpec | None = Field(None, description="a stereo pair near a gripper (thesis §4.2.2)")
    sim: SimSettings = SimSettings()
    faults: SimFaults | None = Field(None, description="default uncertainty of this cell in simulation")
    source: str = ""

    @model_validator(mode="after")
    def _harness_or_hand(self) -> Cell:
        if self.hand is None and self.board is None and not self.cords:
            raise ValueError("a cell needs a `board` (a harness cell), a `hand` (a hand cell) or `cords` (a cord cell)")
        if self.programmer is not None:
            if self.board is None:
                raise ValueError("a `programmer` programs a harness cell: it needs a `board`")
            if self.programmer.goal not in self.branches:
                raise ValueError(f"programmer.goal `{self.programmer.goal}` is not one of the branches ({', '.join(self.branches)})")
            if self.programmer.arm not in self.arms:
                raise ValueError(f"programmer.arm `{self.programmer.arm}` is not one of the cell's arms")
        if self.stereo is not None and (self.stereo.arm not in self.arms or self.arms[self.stereo.arm].tool != "gripper"):
            raise ValueError(f"stereo.arm `{self.stereo.arm}` must be one of the cell's arms that carries a gripper")
        return self

    def connector(self, branch: str) -> ConnectorType:
        return self.connector_types[self.branches[branch].connector_type]

    def shift_targets(self) -> set[str]:
        """The names ``faults.shift`` may aim at: the cell's holders, clips and branches."""
        return {*self.holders, *self.clips, *self.branches}

    def warehouse_order(self) -> list[str]:
        """The branches by their warehouse slot, +y first: the order a programming session steps through them in."""
        return sorted(self.branches, key=lambda b: -self.branches[b].warehouse.xyz[1])

    def holder_for(self, branch: str) -> Holder:
        """The holder that receives ``branch``'s connector."""
        for holder in self.holders.values():
            if holder.branch == branch:
                return holder
        raise KeyError(f"cell `{self.name}` has no holder for branch `{branch}`")

    def clip_pose(self, clip: str) -> Pose:
        return self.clips[clip].pose.pose()

    def past_connector(self, branch: str, along: float = 0.0, height: float = 0.0) -> Pose:
        """The point ``along`` past ``branch``'s locked connector's back face, the way its wires leave it (world +x), and
        ``height`` over the connector's centre."""
        return self.holder_for(branch).pose.pose().offset((self.connector(branch).depth / 2 + along, 0.0, height))


def load_cell(path: Path, diags: Diagnostics, shown_as: str | None = None) -> Cell | None:
    """Load and validate a cell file; errors go to ``diags``."""
    node = load_yaml(path, diags, shown_as)
    if node is None:
        return None
    if not node.is_map:
        diags.error(node.loc, "", "a cell description must be a mapping with `tactree_cell: 1`")
        return None
    data = node.plain()
    data.setdefault("source", str(path))
    cell = validate_located(Cell, node, diags, "", data=data)
    if cell is not None and not _check_references(cell, node, diags):
        return None
    if cell is not None and cell.hand is not None:
        return _with_phase_models(cell, cell.hand, path, node, diags)
    return cell


def _with_phase_models(cell: Cell, hand: HandSetup, path: Path, node: Located, diags: Diagnostics) -> Cell | None:
    """Resolve the hand's phase-model files next to the cell file and check each fits the hand: one per sensorized
    finger, observing what its sensor gives, with as many states as its entry says."""
    entries = node.value["hand"].value.get("phase_models")
    fingers = SENSED[hand.kind]
    resolved = []
    before = len(diags.items)
    for i, entry in enumerate(hand.phase_models):
        where = entries.value[i].loc if isinstance(entries, Located) and isinstance(entries.value, list) else node.loc
        if len(entry.files) != len(fingers):
            diags.error(where, f"hand.phase_models[{i}].files", f"{len(entry.files)} files for the {len(fingers)} sensorized "
                        f"fingers of the {hand.kind} ({', '.join(fingers)})")
            continue
        files = [str((path.parent / f).resolve()) for f in entry.files]
        for file in files:
            try:
                read_hmm_file(Path(file), features=entry.features(hand.kind), gains=entry.states)
            except SpecError as exc:
                diags.items.extend(exc.diagnostics)
        resolved.append(entry.model_copy(update={"files": files}))
    motion = {}
    for name, file in hand.motion_models.items():
        motion[name] = str((path.parent / file).resolve())
        try:
            read_hmm_file(Path(motion[name]))
        except SpecError as exc:
            diags.items.extend(exc.diagnostics)
    if len(diags.items) > before:
        return None
    return cell.model_copy(update={"hand": hand.model_copy(update={"phase_models": resolved, "motion_models": motion})})


def _check_references(cell: Cell, node: Located, diags: Diagnostics) -> bool:
    """Branches must name a known connector type, holders and clips a known branch, the cell's ``faults.shift`` its
    own bodies; errors at the reference."""
    before = len(diags.items)
    refs = (("branches", "connector_type", cell.connector_types, "connector type"), ("holders", "branch", cell.branches, "branch"),
            ("clips", "branch", cell.branches, "branch"))
    for section, key, known, noun in refs:
        if section not in node.value:
            continue
        for name, entry in node.value[section].value.items():
            ref = entry.value.get(key)
            if ref is not None and ref.value not in known:
                diags.error(ref.loc, f"{section}.{name}.{key}", f"unknown {noun} `{ref.value}`" + did_you_mean(str(ref.value), known))
    if cell.faults is not None:  # the cell's own default faults may aim `shift` only at its own bodies
        check_shift_targets(node.value["faults"], cell.faults, cell, diags)
    return len(diags.items) == before
