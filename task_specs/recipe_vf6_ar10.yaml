# Experiment 2 of thesis ch. 6 (§6.3.4, Fig. 6.7): the mock recipe on the simulated wearable AR10 with the ch. 6
# shared autonomy — one six-state grasp–release HMM per finger on the velocity–force plane. The sequence: unscrew
# the jar's lid HIGH and carry it aside MEDIUM, put the ball in LOW, hold the bottle MEDIUM and pour it HIGH, then
# grasp the glass LOW, lift it and let it go. The levels are felt on one motor (the maximum vibration is HIGH's, 2.5 N) and
# judged by the operator. A trial fails if an object slips out or falls, or the grip ever passes 3.5 N (a guard on
# the whole task). Without shared autonomy: --var controller=constant_gain. Run with --rate 100.
tactree: 1
name: recipe-vf6-ar10
cell: cells/ar10_kitchen.yaml
include: [lib/recipe_ops.yaml]
vars:
  controller: shared_autonomy
  k_max: 4             # the free-motion (and constant) gain of bench/gain_design.py

tree:
  sequence:
    - use: open_jar
      name: Jar lid, HIGH then MEDIUM
      with: {grip: HIGH, carry: MEDIUM, controller: "${controller}", states: 6, observation: velocity_force, k_max: "${k_max}"}
    - use: ball_into_jar
      name: Ball, LOW
      with: {grip: LOW, controller: "${controller}", states: 6, observation: velocity_force, k_max: "${k_max}"}
    - use: pour_bottle
      name: Bottle, MEDIUM then HIGH
      with: {hold: MEDIUM, pour: HIGH, controller: "${controller}", states: 6, observation: velocity_force, k_max: "${k_max}"}
    - use: lift_glass
      name: Glass, LOW
      with: {grip: LOW, controller: "${controller}", states: 6, observation: velocity_force, k_max: "${k_max}"}
    - {skill: reach, name: Return, to: home}
  hold: [{condition: grip_force_below, limit: 3.5}]
