"""Build the MuJoCo model of a harness cell from its cell description (MjSpec, procedurally).

Everything comes from the cell file: the jig board, the snap-fit holders and
routing clips at their poses (moved by the sampled pose errors of
:mod:`tactree.sim.fault_sample`), the branch warehouse with each branch's connector
hung on a shelf and its wires hanging below, the two UR5e arms with the
gripper or the taping gun, the wrist F/T sensors and the depth camera over
the board.

Fidelity presets (``sim.fidelity`` in the cell):

* ``fast`` (default): the cell's ``sim.timestep`` (4 ms in the shipped
  cell), wire segments of ``wire.segment_length`` (50 mm) and no wire–wire
  contacts, so wires pass through each other;
* ``high``: a 2 ms step, segments a third as long and wire–wire contacts on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from tactree.cell import PLATE_HEIGHT, Cell, ConnectorType, StereoSpec
from tactree.errors import BackendError
from tactree.sim.end_effectors import GripperParts, GunParts, add_gripper, add_taping_gun
from tactree.sim.fault_sample import FaultSample
from tactree.sim.fixtures import TAB_ARMATURE, ClipGeometry, HolderGeometry, add_clip, add_holder
from tactree.sim.spatial import quat_from_matrix, quat_from_rpy, rot_z, rpy_matrix
from tactree.sim.ur5e import ARM_COLLISION, ENV_COLLISION, HOLDER_COLLISION, WIRE_COLLISION, add_ur5e
from tactree.sim.wires import WireChain, add_wire
from tactree.stereo_rig import stereo_cameras

__all__ = ["ArmParts", "CellScene", "build_scene", "stereo_camera_names", "PLATE_HEIGHT", "LATCH_LIP"]

LATCH_LIP = 0.003
"""How far the latch plate sticks out on either side of the housing (the tabs' 3 mm bend, §3.3.4) [m]."""
BACK_SHELL = 0.006
"""How far the latch plate reaches past the wire face (+x), under the wires' exit pieces, so the wires drop
beyond its edge and never under the housing [m]."""
NOSLIP_ITERATIONS = 4
"""No-slip solver passes per step (see :func:`build_scene`)."""
HIGH_FIDELITY_MEMORY = 512 * 2**20
"""Arena size of the ``high`` preset's model [bytes]."""
HIGH_FIDELITY_TIMESTEP = 0.002
"""Physics step of the ``high`` preset [s]."""
_BOARD_THICKNESS = 0.02
_ENV = {"contype": ENV_COLLISION, "conaffinity": ENV_COLLISION | WIRE_COLLISION | ARM_COLLISION}
_SHELF_HEIGHT = 0.02
WAREHOUSE_MAGNET = 3.0
"""Pull of a warehouse shelf's magnet strip on the connector resting on it [N]."""


@dataclass(frozen=True)
class ArmParts:
    name: str
    base_pos: np.ndarray
    base_quat: np.ndarray
    home: np.ndarray
    gripper: GripperParts | None
    gun: GunParts | None
    tcp_pos: np.ndarray


@dataclass
class CellScene:
    """A compiled cell: the model and the names the backend looks things up by."""

    cell: Cell
    model: mujoco.MjModel
    arms: dict[str, ArmParts]
    wires: list[WireChain]
    connectors: dict[str, str]
    """Branch → connector body name."""
    holder_frames: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    """Holder name → true (after pose error) position and rotation of the locked connector centre."""
    clip_frames: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    """Clip name → true position and rotation of the clip's channel frame."""
    clip_geometry: ClipGeometry = field(default_factory=ClipGeometry)
    magnets: list[str] = field(default_factory=list)
    """Adhesion actuators of the warehouse shelves (switched on for the whole run)."""
    tape_welds: dict[str, str] = field(default_factory=dict)
    """Wire segment body → the (inactive) weld that tapes it in place."""


def _placed(xyz: list[float], rpy: list[float], offset: tuple[np.ndarray, float]) -> tuple[np.ndarray, np.ndarray]:
    """A pose moved by a sampled board-plane offset and yaw error: (position, rotation matrix)."""
    delta, yaw = offset
    return np.asarray(xyz, dtype=float) + delta, rot_z(yaw) @ rpy_matrix(rpy)


def _add_connector(spec_body: mujoco.MjsBody, name: str, pos: np.ndarray, quat: np.ndarray, conn: ConnectorType) -> mujoco.MjsBody:
    body = spec_body.add_body(name=name, pos=pos, quat=quat)
    body.add_freejoint(name=f"{name}/free")
    centre, half = conn.housing()
    solid = {"contype": ENV_COLLISION, "conaffinity": ENV_COLLISION | WIRE_COLLISION | ARM_COLLISION, "friction": [0.5, 0.005, 0.0001],
             "solref": [0.004, 1.0], "solimp": [0.95, 0.99, 0.0005, 0.5, 2]}
    body.add_geom(name=f"{name}/housing", type=mujoco.mjtGeom.mjGEOM_BOX, size=half.tolist(), pos=centre.tolist(), mass=conn.mass * 0.8, rgba=[0.1, 0.1, 0.1, 1], **solid)
    body.add_geom(name=f"{name}/plate", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[conn.depth / 2 + BACK_SHELL / 2, conn.width / 2 + LATCH_LIP, PLATE_HEIGHT / 2],
                  pos=[BACK_SHELL / 2, 0, -conn.length / 2 + PLATE_HEIGHT / 2], mass=conn.mass * 0.2, rgba=[0.25, 0.25, 0.25, 1], **solid)
    return body


def build_scene(cell: Cell, sample: FaultSample) -> CellScene:
    """Compile the MuJoCo model of ``cell`` with the pose and material errors of ``sample``."""
    if set(cell.arms) != {"left", "right"} or cell.arms["left"].tool != "gripper" or cell.arms["right"].tool != "taping_gun":
        raise BackendError(f"{cell.source}: the sim backend needs `arms:` with `left` (tool: gripper) and `right` (tool: taping_gun)")
    high = cell.sim.fidelity == "high"
    spec = mujoco.MjSpec()
    spec.modelname = cell.name
    spec.compiler.degree = False
    spec.option.timestep = min(cell.sim.timestep, HIGH_FIDELITY_TIMESTEP) if high else cell.sim.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10
    # MuJoCo's soft friction lets a squeezed part creep (≈ 1 mm at 10 N on the pad); a few no-slip iterations
    # make static friction hold, so a 20 N grasp slips at 2·0.7·20 = 28 N, the slip of Fig. 3.4.
    spec.option.noslip_iterations = NOSLIP_ITERATIONS
    if high:
        spec.memory = HIGH_FIDELITY_MEMORY  # wire–wire contacts need a larger constraint arena
    # The offscreen buffer only as large as the biggest image rendered (the camera, a 640×480 video):
    # software GL pays per buffer pixel on every frame.
    spec.visual.global_.offwidth = max(640, cell.camera.width)
    spec.visual.global_.offheight = max(480, cell.camera.height)
    world = spec.worldbody
    world.add_light(name="sun", pos=[0, -0.5, 2.5], dir=[0, 0.2, -1], diffuse=[0.8, 0.8, 0.8])
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[3, 3, 0.1], pos=[0, 0, cell.board.height - 0.75],
                   rgba=[0.55, 0.55, 0.5, 1], **_ENV)
    bx, by = (v / 2 for v in cell.board.size)
    world.add_geom(name="board", type=mujoco.mjtGeom.mjGEOM_BOX, size=[bx, by, _BOARD_THICKNESS / 2],
                   pos=[0, 0, cell.board.height - _BOARD_THICKNESS / 2], rgba=[0.75, 0.65, 0.45, 1], friction=[0.4, 0.005, 0.0001], **_ENV)

    scene = CellScene(cell, None, {}, [], {})  # type: ignore[arg-type]
    _add_fixtures(spec, world, cell, sample, scene, spec.option.timestep)
    _add_branches(spec, world, cell, sample, scene, high)
    for name, mount in cell.arms.items():
        pos, rot = np.asarray(mount.base.xyz, dtype=float), mount.base.rpy
        quat = quat_from_rpy(rot)
        flange = add_ur5e(spec, world, name, pos, quat)
        flange.add_site(name=f"{name}/ft")
        spec.add_sensor(name=f"{name}/ft_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{name}/ft")
        spec.add_sensor(name=f"{name}/ft_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"{name}/ft")
        gripper = gun = None
        if mount.tool == "gripper":
            gripper = add_gripper(spec, flange, name, sample.faults.gripper_friction)
            tcp = gripper.tcp_pos
        else:
            gun = add_taping_gun(spec, flange, name)
            tcp = gun.tcp_pos
        scene.arms[name] = ArmParts(name, pos, quat, np.asarray(mount.home, dtype=float), gripper, gun, tcp)
        if cell.stereo is not None and cell.stereo.arm == name:
            _add_stereo_pair(flange, cell.stereo, tcp)
    _add_cameras(world, cell)
    for wire in scene.wires:
        for body in wire.bodies:
            eq = spec.add_equality(name=f"tape/{body}", type=mujoco.mjtEq.mjEQ_WELD, name1=body, objtype=mujoco.mjtObj.mjOBJ_BODY,
                                   active=False, solref=[2 * spec.option.timestep, 1.0], solimp=[0.99, 0.999, 0.001, 0.5, 2])
            scene.tape_welds[body] = eq.name
    scene.model = spec.compile()
    return scene


def _add_fixtures(spec: mujoco.MjSpec, world: mujoco.MjsBody, cell: Cell, sample: FaultSample, scene: CellScene, timestep: float) -> None:
    # The tab joints' damping acts outside the contact solver under implicitfast: above armature / timestep
    # a tab no longer pushes back and a connector slips through it (see tactree.sim.fixtures).
    tab_damping = min(HolderGeometry.tab_damping, TAB_ARMATURE / timestep)
    for name, holder in cell.holders.items():
        conn = cell.connector(holder.branch)
        pos, rot = _placed(holder.pose.xyz, holder.pose.rpy, sample.offset(f"holder:{name}"))
        scene.holder_frames[name] = (pos, rot)
        # The holder's own frame sits at the latch plate's centre; its x runs across the plate (the tabs' side)
        # and its -y is the connector's +x, the face the wires leave by.
        plate_centre = pos + rot @ np.array([BACK_SHELL / 2, 0, -conn.length / 2 + PLATE_HEIGHT / 2])
        geometry = HolderGeometry(housing_half=(conn.width / 2 + LATCH_LIP, conn.depth / 2 + BACK_SHELL / 2, PLATE_HEIGHT / 2), seat_depth=0.0015,
                                  tab_force=holder.tab_force, lead_in=0.001, ramp_angle=32.0, friction=0.08,
                                  base_depth=float(plate_centre[2] - cell.board.height), tab_damping=tab_damping)
        add_holder(world, name, plate_centre, quat_from_matrix(rot @ rot_z(np.pi / 2)), geometry)
        for geom in spec.geoms:  # the holder's wire slot: wires pass it, parts and fingers do not
            if geom.name.startswith(f"{name}/"):
                geom.contype, geom.conaffinity = HOLDER_COLLISION, ENV_COLLISION
    geometry = ClipGeometry(wire_radius=cell.wire.radius)
    scene.clip_geometry = geometry
    for name, clip in cell.clips.items():
        pos, rot = _placed(clip.pose.xyz, clip.pose.rpy, sample.offset(f"clip:{name}"))
        scene.clip_frames[name] = (pos, rot)
        add_clip(world, name, pos, quat_from_matrix(rot), geometry)


def _add_branches(spec: mujoco.MjSpec, world: mujoco.MjsBody, cell: Cell, sample: FaultSample, scene: CellScene, high: bool) -> None:
    wire_model = cell.wire.model_copy(update={"segment_length": cell.wire.segment_length / 3}) if high else cell.wire
    rigidity = cell.wire.bend_stiffness * cell.wire.segment_length  # EI: the same wire whatever the segments
    for name, branch in cell.branches.items():
        conn = cell.connector(name)
        pos, rot = _placed(branch.warehouse.xyz, branch.warehouse.rpy, sample.offset(f"branch:{name}"))

        # Two rails under the latch plate's lips, as long as the plate, with a magnet strip that holds the
        # plate down against the pull of wires hanging from one face (a light pick lifts it off).
        shelf = world.add_body(name=f"warehouse/{name}", pos=pos, quat=quat_from_matrix(rot))
        rail_half = np.array([conn.depth / 2 + BACK_SHELL / 2, LATCH_LIP / 2, _SHELF_HEIGHT / 2])
        for side in (-1.0, 1.0):
            centre = np.array([BACK_SHELL / 2, side * (conn.width / 2 + LATCH_LIP / 2), -conn.length / 2 - _SHELF_HEIGHT / 2])
            shelf.add_geom(name=f"warehouse/{name}_rail{int(side > 0)}", type=mujoco.mjtGeom.mjGEOM_BOX, size=rail_half, pos=centre,
                           rgba=[0.4, 0.4, 0.45, 1], friction=[0.8, 0.005, 0.0001], margin=0.0005, **_ENV)
        magnet = spec.add_actuator(name=f"warehouse/{name}_magnet", target=shelf.name, trntype=mujoco.mjtTrn.mjTRN_BODY)
        magnet.set_to_adhesion(gain=WAREHOUSE_MAGNET)
        magnet.ctrlrange = [0.0, 1.0]
        magnet.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        scene.magnets.append(magnet.name)
        exits = conn.exit_heights(branch.wires)
        body = _add_connector(world, f"{name}/connector", pos, quat_from_matrix(rot), conn)
        scene.connectors[name] = body.name
        for k, z in enumerate(exits):
            scene.wires.append(add_wire(body, f"{name}/wire{k}", name, k, np.array([conn.depth / 2, 0.0, z]),
                                        BACK_SHELL + cell.wire.radius, branch.wire_length, wire_model, rigidity, sample.wire_stiffness.get(name, 1.0),
                                        sample.wire_friction.get(name, 1.0), self_contact=high))


def stereo_camera_names(arm: str) -> tuple[str, str]:
    """The MuJoCo cameras of ``arm``'s stereo pair, in :func:`~tactree.stereo_rig.stereo_cameras` order."""
    return f"{arm}/stereo_a", f"{arm}/stereo_b"


def _add_stereo_pair(flange: mujoco.MjsBody, stereo: StereoSpec, tcp: np.ndarray) -> None:
    """The pair of §4.2.2 on the flange, placed and aimed as :mod:`tactree.stereo_rig` computes from the tool centre
    point ``tcp`` (the flange's axes are the tool frame's; a MuJoCo camera looks along its −z with its y up, the rig's
    frames are OpenCV's)."""
    for name, cam in zip(stereo_camera_names(stereo.arm), stereo_cameras(stereo), strict=True):
        x, y = cam.rotation[:, 0], -cam.rotation[:, 1]
        flange.add_camera(name=name, pos=(np.asarray(tcp) + cam.position).tolist(), xyaxes=[*x.tolist(), *y.tolist()], fovy=float(np.degrees(stereo.fovy)))


def _add_cameras(world: mujoco.MjsBody, cell: Cell) -> None:
    cam = cell.camera
    # MuJoCo cameras look along their −z: a camera with identity orientation looks straight down.
    world.add_camera(name="depth", pos=cam.xyz, fovy=float(np.degrees(cam.fovy)))
    # The same camera's full sensor, for inspection captures (its renderer makes its own large buffer).
    world.add_camera(name="inspection", pos=cam.xyz, fovy=float(np.degrees(cam.inspection.fovy)))
    world.add_camera(name="overview", pos=[0.0, -1.6, 1.3], xyaxes=[1, 0, 0, 0, 0.63, 0.77], fovy=50)
    # Fixed in the world, turning to look at the routing arm's wrist.
    world.add_camera(name="follow", mode=mujoco.mjtCamLight.mjCAMLIGHT_TARGETBODYCOM, targetbody="left/flange", pos=[0.1, -0.9, 0.6],
                     fovy=40)
