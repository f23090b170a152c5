# A hand cell of thesis ch. 5 (§5.4.1): the simulated gripper with a 3 cm plastic cylinder held at a fixed place,
# and one of 10 simulated operators (sim/operator.py) at the armband. The phase HMMs were trained on the
# 40-grasp data set of §5.4.2 recorded in the simulation (bench/train_phase_models.py).
tactree_cell: 1
name: gripper_fixed_object
hand:
  kind: gripper
  subject: per_trial     # the run's seed picks the operator (seed mod 10): `tactree bench` meets ten of them
  phase_models:
    - states: 2
      files: [../models/gripper_2_left.json, ../models/gripper_2_right.json]
    - states: 3
      files: [../models/gripper_3_left.json, ../models/gripper_3_right.json]
    - states: 4
      files: [../models/gripper_4_left.json, ../models/gripper_4_right.json]
