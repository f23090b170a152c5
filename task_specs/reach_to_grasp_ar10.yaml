# A reach-to-grasp planned in the AR10's synergy subspaces (thesis ch. 7) and executed on the simulated hand: the
# forearm brings the opened hand round the coffee can, plan_reach_to_grasp decodes the `grasp` type's latent
# trajectory from the local back-constrained GP-LVMs of the three HMM phases and blends them (Eq. 7.6–7.9), the
# hand plays the 5 s trajectory, and the forearm lifts the can; the fingertip sensors must still feel it.
#   tactree run task_specs/reach_to_grasp_ar10.yaml [--var method=pca --var q=2]     # a baseline instead
tactree: 1
name: reach-to-grasp-ar10
cell: cells/ar10_coffee.yaml
vars:
  grasp: coffee_can
  object: coffee_can
  method: gplvm_seg
  q: 3
  held: 0.1

tree:
  sequence:
    - {skill: open_hand, name: Open the hand, rate: 2.0}
    - {skill: reach, name: "Reach over the ${object}", to: object, object: "${object}", height: 10cm}
    - {skill: reach, name: "Lower the hand round the ${object}", to: object, object: "${object}", height: 0mm, speed: 0.15}
    - planner: plan_reach_to_grasp
      name: Plan the ${grasp} grasp
      hand: ar10
      grasp: ${grasp}
      latent_dim: ${q}
      method: ${method}
      out: grasp_plan
    - {skill: play_hand_trajectory, name: "Close on the ${object}", trajectory: $grasp_plan}
    - sequence:
        - {skill: reach, name: "Lift the ${object}", to: object, object: "${object}", height: 12cm, speed: 0.15}
        - {skill: wait, name: Hold it up, duration: 1s}
      name: Carry the ${object}
      hold:
        - {condition: grip_force_above, limit: "${held}", debounce: 0.2s}
