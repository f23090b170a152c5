# Experiment 1 of thesis ch. 6 (§6.3.3) on the simulated AR10: static grasp-force regulation. The simulated
# operator, feeling only the two-motor band encoding, grasps the hung ball to 1.0, 1.4 and 1.8 N on the thumb in
# a row, each held ± 0.1 N for 5 s, with the shared autonomy of ch. 6: one six-state grasp–release HMM per finger
# on the velocity–force plane (free motion, grasp high / medium, regulation, release medium / high), gains
# k_max / (k_min + k_max)/2 / k_min by state. Without shared autonomy: --var controller=constant_gain.
#   tactree run task_specs/hitl_ar10_static_regulation.yaml --rate 100 [--seed N: operator N mod 10]
tactree: 1
name: hitl-ar10-static-regulation
cell: cells/ar10_fixed_object.yaml
vars:
  controller: shared_autonomy

tree:
  sequence:
    - skill: grasp_hmm_gain
      name: Regulate 1.0 N
      controller: ${controller}
      observation: velocity_force
      states: 6
      target: 1.0
      timeout: 60s
    - skill: grasp_hmm_gain
      name: Regulate 1.4 N
      controller: ${controller}
      observation: velocity_force
      states: 6
      target: 1.4
      timeout: 60s
    - skill: grasp_hmm_gain
      name: Regulate 1.8 N
      controller: ${controller}
      observation: velocity_force
      states: 6
      target: 1.8
      max_force: 3.5
      timeout: 60s
