# The recipe-preparation experiment of thesis §5.4 / §5.5.7 (Fig. 5.6) on the simulated wearable AR10, its six
# grasps at HIGH / LOW / MEDIUM / HIGH / LOW / MEDIUM: (i) grasp the jar's slippery lid HIGH, unscrew it and open
# the jar; (ii) put the small ball into it LOW; (iii) hold the bottle MEDIUM while the free hand unscrews its cap;
# (iv) HIGH, pour it into the jar; (v) hold the glass LOW while the jar is poured into it; (vi) MEDIUM, deliver it.
# The operator feels the grip on one motor, its duty the grip over 3 N, and judges each level themselves; the 3-state
# shared autonomy against --var controller=constant_gain. A step fails when its grip lets the object slip out; the
# simulator's ground truth counts the rest (the lid slid round, the bottle crumpled, the glass dented: re-grasp).
# bench/recipe.py runs the 10 operators × 2 controllers. Run with --rate 100.
tactree: 1
name: recipe-ar10
cell: cells/ar10_kitchen.yaml
include: [lib/recipe_ops.yaml]
vars:
  controller: shared_autonomy
  lid: HIGH
  ball: LOW
  bottle_cap: MEDIUM
  bottle_pour: HIGH
  glass_pour: LOW
  glass_deliver: MEDIUM

tree:
  sequence:
    - use: open_jar
      name: (i) Open the jar, ${lid}
      with: {grip: "${lid}", carry: "${lid}", controller: "${controller}"}
    - use: ball_into_jar
      name: (ii) Ball into the jar, ${ball}
      with: {grip: "${ball}", controller: "${controller}"}
    - use: pour_bottle
      name: (iii–iv) Bottle, ${bottle_cap} then ${bottle_pour}
      with: {hold: "${bottle_cap}", pour: "${bottle_pour}", controller: "${controller}"}
    - use: deliver_glass
      name: (v–vi) Glass, ${glass_pour} then ${glass_deliver}
      with: {hold: "${glass_pour}", deliver: "${glass_deliver}", controller: "${controller}"}
    - {skill: reach, name: Return, to: home}
