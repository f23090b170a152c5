# The whole three-branch harness of thesis §3.4 (MO6, LU11, LU10) on the
# default cell, with recovery (lib/harness_ops.yaml). Per branch: place the
# connector (PC, grasping it where the fingertip ToF finds it hanging; on a
# failed insertion, a search around the nominal pose),
# route its wires through every clip on the line from its holder (R; LU11's
# four, clip4 too, as Fig. 3.14's push-down has them; on wires that slipped
# out or a clip that does not hold them, route again from the first clip the
# ToF finds empty), push them home (PD),
# and tape them before the first clip while the gripper holds them (G, T).
# Tactile thresholds per connector as in §3.4.1. MO6 and LU10 come in 25 cm
# past their holders (wire_lead), and R pushes LU10's wires in past each clip:
# on the routing bench (docs/benchmarks.md) that routed them more often.
tactree: 1
name: harness-3branch
cell: cells/harness_3branch.yaml
include: [lib/harness_ops.yaml]

tree:
  sequence:
    - use: assemble_branch
      name: Branch MO6
      with: {connector: MO6, threshold: 0.30, clips: [clip1, clip6, clip7], sides: [-1, -1, -1], wires: 4, tape_at: clip1,
             wire_lead: 0.25}
    - use: assemble_branch
      name: Branch LU11
      with: {connector: LU11, threshold: 0.20, clips: [clip2, clip3, clip4, clip5], sides: [-1, -1, -1, -1], wires: 3, tape_at: clip2}
    - use: assemble_branch
      name: Branch LU10
      with: {connector: LU10, threshold: 0.25, clips: [clip8, clip9], sides: [-1, -1], wires: 2, tape_at: clip8,
             wire_lead: 0.25, push_side: 1}
