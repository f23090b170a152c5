# The LU11 branch of the thesis harness (§3.4.2) written in the explicit
# dialect: a recovery subtree for the insertion, a planner for the grasp
# height of Eq. 3.5, guards, and both arms working in parallel at the end.
tactree: 1
name: harness-lu11-demo
cell: cells/harness_3branch.yaml
include: [lib/harness_ops.yaml]

vars:
  branch: LU11
  threshold: 0.20

tree:
  sequence:
    - use: place_with_recovery
      name: Place ${branch} connector
      with: {connector: "${branch}", threshold: "${threshold}"}
    - planner: grasp_height
      name: Grasp height (Eq. 3.5)
      branch: ${branch}
      wires: 3
      out: lu11_grasp_z
    - skill: grasp_wires
      name: Grasp 3 ${branch} wires
      pick_from: ${branch}
      wires: 3
      height: $lu11_grasp_z
      proximity: true
      pre: [{condition: force_below, limit: 5N}]
      post: [grasped]
      timeout: 20s
    - use: route_branch
      with: {pick_from: "${branch}", clips: [clip2, clip3, clip5], sides: [-1, -1, -1]}
    - parallel:
        - skill: gripper
          name: Release wires
          width: 30mm
        - skill: tape
          name: First taping
          clips: [clip2]
          x_offset: [-0.03]
          z_offset: [0]
          rotation: [-10.0]
      policy: all
