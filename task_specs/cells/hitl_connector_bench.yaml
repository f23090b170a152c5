# The wiring bench of the human-in-the-loop programming case study (thesis ch. 4, §4.3, Fig. 4.2): the three-branch
# harness cell (harness_3branch.yaml, whose geometry and sources this copies) with an operator who wears an sEMG
# bracelet on each forearm and a vibrotactile motor. The three branches hung in the warehouse are State 1's
# picking options in warehouse order MO6, LU11, LU10 (`left` steps toward MO6, `right` toward LU10). Board frame
# and units as in harness_3branch.yaml. The simulated operator (`per_trial`: the run's seed picks one of the ten
# subjects) was asked to program LU10.
tactree_cell: 1
name: hitl_connector_bench
board:
  size: [1.0, 0.6]
  height: 0.0

connector_types:
# width/depth: the housing between the fingers / front to wire exit face;
# grasp_height: where the finger-pad centre holds it, above the housing centre,
# so the fingertips clear the holder's snap-fit tabs.
  MO6:  {poles: 6, length: 0.032, first_wire_offset: 0.0045, pitch: 0.0046, width: 0.015, depth: 0.016, mass: 0.018, grasp_height: 0.011}
  LU11: {poles: 3, length: 0.022, first_wire_offset: 0.0040, pitch: 0.0050, width: 0.012, depth: 0.014, mass: 0.012, grasp_height: 0.016}
  LU10: {poles: 2, length: 0.022, first_wire_offset: 0.0040, pitch: 0.0050, width: 0.011, depth: 0.012, mass: 0.010, grasp_height: 0.016}

branches:
  MO6:
    connector_type: MO6
    wires: 4
    wire_length: 0.55
    warehouse: {xyz: [-0.60, 0.10, 0.20], rpy: [0, 0, 0]}
  LU11:
    connector_type: LU11
    wires: 3
    wire_length: 0.50
    warehouse: {xyz: [-0.60, 0.00, 0.20], rpy: [0, 0, 0]}
  LU10:
    connector_type: LU10
    wires: 2
    wire_length: 0.45
    warehouse: {xyz: [-0.60, -0.10, 0.20], rpy: [0, 0, 0]}

# Snap-fit holders (§3.3.4): pose = the locked connector's centre (insertion
# along the holder's −z); seat_depth = how far above its locked pose the
# insertion starts (above the tabs); tab_force = force bending one tab 3 mm.
# Tab forces are set so the simulated insertion peaks sit where the thesis
# puts them: LU11 ≈ 10 N (measured, §3.4.1), MO6 ≈ 12 N (FEA: 15 N from
# 10.6 N tabs, Eq. 3.3–3.4; our 32° ramps need 8 N tabs for it), all below
# the tactile thresholds' forces (bench/tactile_calibration.py).
holders:
  holder_MO6:  {branch: MO6,  pose: {xyz: [-0.40, 0.15, 0.03]}, seat_depth: 0.012, tab_force: 8.0}
  holder_LU11: {branch: LU11, pose: {xyz: [-0.40, 0.00, 0.03]}, seat_depth: 0.012, tab_force: 7.0}
  holder_LU10: {branch: LU10, pose: {xyz: [-0.40, -0.15, 0.03]}, seat_depth: 0.012, tab_force: 8.5}

# The routing arm (left) carries the gripper with the sensorized finger, the
# other arm (right) the taping gun (§3.2); both are UR5e on the board's long
# sides, facing each other. Home: tool pointing down above the board.
arms:
  left:  {base: {xyz: [-0.25, -0.45, 0.0], rpy: [0, 0, -90]}, home: [0, -90, 90, -90, -90, 0], tool: gripper}
  right: {base: {xyz: [0.10, 0.45, 0.0], rpy: [0, 0, 90]}, home: [0, -90, 90, -90, -90, 0], tool: taping_gun}

# Physics: a 4 ms step and 50 mm wire segments run the cell ≈ 2–3× real time on
# one core; `fidelity: high` takes 2 ms, 17 mm segments and wire–wire contacts.
sim: {timestep: 0.004, fidelity: fast}
wire: {radius: 0.0012, segment_length: 0.05, bend_stiffness: 0.001, damping: 0.0002, mass_per_length: 0.024, friction: 0.5}

clips:
# Routing clips (§3.3.5), in a line along +x from each branch's holder (the
# route the branch is laid along); branch = whose route passes it (what the
# ground truth of a campaign checks the clip against); pose = a clipped wire's centre.
  clip1: {branch: MO6, pose: {xyz: [-0.22, 0.15, 0.02], rpy: [0, 0, 0]}}
  clip6: {branch: MO6, pose: {xyz: [-0.14, 0.15, 0.02], rpy: [0, 0, 0]}}
  clip7: {branch: MO6, pose: {xyz: [-0.06, 0.15, 0.02], rpy: [0, 0, 0]}}
  clip2: {branch: LU11, pose: {xyz: [-0.22, 0.00, 0.02], rpy: [0, 0, 0]}}
  clip3: {branch: LU11, pose: {xyz: [-0.14, 0.00, 0.02], rpy: [0, 0, 0]}}
  clip4: {branch: LU11, pose: {xyz: [-0.10, 0.00, 0.02], rpy: [0, 0, 0]}}
  clip5: {branch: LU11, pose: {xyz: [-0.06, 0.00, 0.02], rpy: [0, 0, 0]}}
  clip8: {branch: LU10, pose: {xyz: [-0.22, -0.15, 0.02], rpy: [0, 0, 0]}}
  clip9: {branch: LU10, pose: {xyz: [-0.14, -0.15, 0.02], rpy: [0, 0, 0]}}

# The stereo pair near the end effector (§4.2.2) that the programs' insertion looks with; the rig's figures are
# ours (the thesis gives none, see StereoSpec).
stereo: {arm: left}

# The programming session's operator (thesis ch. 4).
programmer:
  subject: per_trial
  goal: LU10
  arm: left
