# A hand cell of thesis ch. 5 (§5.4.1): the simulated ar10 with a 6 cm plastic ball hung at a fixed place,
# and one of 10 simulated operators (sim/operator.py) at the armband. The phase HMMs were trained on the
# 40-grasp data set of §5.4.2 recorded in the simulation, the ch. 6 ones on its 12 grasp–release cycles
# (bench/train_phase_models.py).
tactree_cell: 1
name: ar10_fixed_object
hand:
  kind: ar10
  subject: per_trial     # the run's seed picks the operator (seed mod 10): `tactree bench` meets ten of them
  phase_models:
    - states: 2
      files: [../models/ar10_2_thumb.json, ../models/ar10_2_index.json, ../models/ar10_2_middle.json]
    - states: 3
      files: [../models/ar10_3_thumb.json, ../models/ar10_3_index.json, ../models/ar10_3_middle.json]
    - states: 4
      files: [../models/ar10_4_thumb.json, ../models/ar10_4_index.json, ../models/ar10_4_middle.json]
    - states: 6                  # ch. 6: the grasp–release model on the velocity–force plane (§6.3.2)
      observation: velocity_force
      files: [../models/ar10_vf6_thumb.json, ../models/ar10_vf6_index.json, ../models/ar10_vf6_middle.json]
