
- type: PC
  name: Place LU11 connector
  connector: LU11
  vel_max: -0.01
  indicator_threshold: 0.20
- type: PD
  name: Push down 3 LU11 wires
  clips: [clip5, clip4, clip3, clip2]
  side: [-1, -1, -1, -1]
- type: R
  name: Route 3 LU11 wires
  pick_from: LU11
  up_hole: True
  clips: [clip2, clip3, clip5]
  offset: [0.0, 0.08, 0.0]
  rotation: [10.0, 0.0, 0.0]
  lateral: [0, -1, 0]
- type: G
  name: Grasp 3 LU11 wires
  pick_from: LU11
  wires: 3
  proximity: true
- type: T
  name: First taping
  clips: [clip2]
  x_offset: [-0.03]
  z_offset: [0]
  rotation: [-10.0]

