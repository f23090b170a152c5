# The programming-by-demonstration cell of thesis §6.3.5: the Robotiq-like tactile gripper on a Panda-like 7-DoF arm
# (Franka Emika's DH table), a table and the wooden block of the demonstrations (sim/panda.py). The teacher's operator
# sets the grip through the gripper's 3-state shared autonomy (ch. 5); `tactree teach` records and learns from them.
tactree_cell: 1
name: panda_block
hand:
  kind: gripper
  mount: panda
  workpiece: block
  subject: 0
  phase_models:
    - states: 3
      files: [../models/gripper_3_left.json, ../models/gripper_3_right.json]
