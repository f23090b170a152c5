# A hand cell of thesis ch. 5 (§5.4.1): the simulated ar10 with a 6 cm plastic ball hung at a fixed place,
# and simulated operator 0 of 10 (sim/operator.py) at the armband. The phase HMMs were trained on the
# 40-grasp data set of §5.4.2 recorded in the simulation (bench/train_phase_models.py).
tactree_cell: 1
name: ar10_fixed_object
hand:
  kind: ar10
  subject: 0
  phase_models:
    - states: 2
      files: [../models/ar10_2_thumb.json, ../models/ar10_2_index.json, ../models/ar10_2_middle.json]
    - states: 3
      files: [../models/ar10_3_thumb.json, ../models/ar10_3_index.json, ../models/ar10_3_middle.json]
    - states: 4
      files: [../models/ar10_4_thumb.json, ../models/ar10_4_index.json, ../models/ar10_4_middle.json]
