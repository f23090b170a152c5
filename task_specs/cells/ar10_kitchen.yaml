# The recipe cell of thesis §5.4 and §6.3.4 (Figs. 5.6, 6.7): the simulated AR10 on a wearable support over a
# kitchen table — a glass jar with a slippery screw lid, a small light ball, a deformable bottle to pour from and a
# thin plastic glass — and one of 10 simulated operators at the armband, the run's seed picks which.
# The thesis gives no sizes, masses or strengths. Sizes fit the AR10's tripod reaching down over them; the strengths
# are tied to the protocols' own limits, not to a success rate (the levels' vibration is full at 2.5 N on the thumb,
# HIGH's, lib/recipe_ops.yaml):
# * the lid (60 mm, smooth plastic, friction 0.3) turns against a 0.03 N·m thread: a tripod turns it from about
#   1.7 N on the thumb, so LOW and MEDIUM slide round it and HIGH turns it;
# * the bottle (44 × 120 mm, 100 g with its contents) dents under 3.5 N of a fingertip, §6.3.4's safety limit; its
#   cap's 0.02 N·m breakaway torque turns it in a LOW grip, not in a MEDIUM one;
# * the glass (44 × 90 mm, 20 g) dents under 2.5 N, a grip past the top of the vibration scale;
# * the ball (36 mm, 10 g) goes into the open jar (48 mm inside).
# `place` is where each goes: the lid aside, the ball and the bottle's mouth over the jar, the glass to the
# person it is handed to. The phase models are the fixed-object cell's (§5.4.2), the ch. 6 ones included (§6.3.4).
tactree_cell: 1
name: ar10_kitchen
hand:
  kind: ar10
  mount: wearable
  subject: per_trial
  home: [-0.45, 0.0, 0.3]
  objects:
    jar:    {shape: jar,    size: 60mm, height: 100mm, mass: 0.03, friction: 0.3, thread: 0.03,
             at: [-0.1, 0.0],   place: [-0.1, -0.25]}
    ball:   {shape: sphere, size: 36mm, mass: 0.01, at: [-0.3, 0.2],    place: [-0.1, 0.0]}
    bottle: {shape: bottle, size: 44mm, height: 120mm, mass: 0.10, crumple: 3.5,
             at: [-0.3, -0.15], place: [-0.1, 0.025]}
    glass:  {shape: glass,  size: 44mm, height: 90mm, mass: 0.02, crumple: 2.5,
             at: [0.1, 0.15],   place: [0.3, 0.15]}
  phase_models:
    - states: 3
      files: [../models/ar10_3_thumb.json, ../models/ar10_3_index.json, ../models/ar10_3_middle.json]
    - states: 6
      observation: velocity_force
      files: [../models/ar10_vf6_thumb.json, ../models/ar10_vf6_index.json, ../models/ar10_vf6_middle.json]
