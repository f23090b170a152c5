tactree_cell: 1
name: panda_thin_block
hand:
  kind: gripper
  mount: panda
  workpiece: thin_block
  subject: 0
  phase_models:
  - states: 3
    files:
    - ../models/gripper_3_left.json
    - ../models/gripper_3_right.json
  motion_models:
    pick_and_place: model.json
