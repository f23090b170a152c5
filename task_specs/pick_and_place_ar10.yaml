# The pick-and-place experiment of thesis §5.4 on the simulated wearable AR10: reach the object, grasp it with a
# tripodal grasp to the strength `level` (N on the thumb) through the 3-state HMM-modulated shared autonomy, lift
# it over the 10 cm wall, put it down on the other side, let go and return. A trial fails if the grip ever passes
# `ceiling` (the target exceeded, §5.4: level + the band's 0.1 N) or drops under `floor` while carried (the object
# slipping out). Constant-gain baseline: --var controller=constant_gain. bench/pick_and_place.py runs the 9
# objects × 3 levels × 2 controllers × 10 operators and scores slip and placement by the simulator's ground truth.
# The phase models were trained at 100 Hz: run with --rate 100.
tactree: 1
name: pick-and-place-ar10
cell: cells/ar10_pick_and_place.yaml
vars:
  object: cube_medium
  level: 1.5
  ceiling: 1.6
  floor: 0.3
  controller: shared_autonomy

tree:
  sequence:
    - skill: reach
      name: Reach over ${object}
      to: object
      object: ${object}
      height: 8cm
    - skill: reach
      name: Lower the hand round ${object}
      to: object
      object: ${object}
      height: 5mm         # the tripod closes a little over the centre: the fingertips clear the table
      speed: 0.15
    - skill: grasp_hmm_gain
      name: Grasp ${object} to ${level} N
      params: {controller: "${controller}", states: 3, target: "${level}", hold: 1s, max_force: "${ceiling}"}
      timeout: 60s
    - sequence:
        - {skill: reach, name: Lift, to: object, object: "${object}", height: 16cm}
        - {skill: reach, name: Over the wall, to: place, object: "${object}", height: 16cm}
        - {skill: reach, name: Put down, to: place, object: "${object}", height: 5mm, speed: 0.15}  # as high as it was grasped
      name: Carry ${object} over the wall
      hold:
        - {condition: grip_force_below, limit: "${ceiling}"}
        - {condition: grip_force_above, limit: "${floor}", debounce: 0.2s}
    - skill: open_hand
      name: Let go
    - {skill: reach, name: Withdraw, to: place, object: "${object}", height: 12cm}
    - {skill: reach, name: Return, to: home}
