# The pick-and-place cell of thesis §5.4 (Fig. 5.4a): the simulated AR10 on a wearable support, moved by the
# wearer's forearm over a table with 9 objects — 3 cubes, 3 cylinders, 3 spheres, each in three sizes and weights —
# and a 10 cm cardboard wall across it; one of 10 simulated operators at the armband, the run's seed picks which.
# The thesis gives neither sizes nor weights: these are 40 / 50 / 60 mm (a cube's edge, a cylinder's or a sphere's
# diameter; cylinders stand as tall as they are wide) at 30 / 60 / 90 g, the range the AR10's tripod holds at
# 1–2 N on its thumb. The phase HMMs are the fixed-object cell's, trained on the hung ball (§5.4.2): the
# experiment asks whether the regulation transfers to other objects.
tactree_cell: 1
name: ar10_pick_and_place
hand:
  kind: ar10
  mount: wearable
  subject: per_trial
  home: [-0.45, 0.0, 0.25]
  wall: {x: 0.0, height: 10cm, thickness: 5mm}
  objects:
    cube_small:       {shape: cube,     size: 40mm, mass: 0.03, at: [-0.36, -0.12], place: [0.12, -0.12]}
    cube_medium:      {shape: cube,     size: 50mm, mass: 0.06, at: [-0.24, -0.12], place: [0.24, -0.12]}
    cube_large:       {shape: cube,     size: 60mm, mass: 0.09, at: [-0.12, -0.12], place: [0.36, -0.12]}
    cylinder_small:   {shape: cylinder, size: 40mm, mass: 0.03, at: [-0.36, 0.0],   place: [0.12, 0.0]}
    cylinder_medium:  {shape: cylinder, size: 50mm, mass: 0.06, at: [-0.24, 0.0],   place: [0.24, 0.0]}
    cylinder_large:   {shape: cylinder, size: 60mm, mass: 0.09, at: [-0.12, 0.0],   place: [0.36, 0.0]}
    sphere_small:     {shape: sphere,   size: 40mm, mass: 0.03, at: [-0.36, 0.12],  place: [0.12, 0.12]}
    sphere_medium:    {shape: sphere,   size: 50mm, mass: 0.06, at: [-0.24, 0.12],  place: [0.24, 0.12]}
    sphere_large:     {shape: sphere,   size: 60mm, mass: 0.09, at: [-0.12, 0.12],  place: [0.36, 0.12]}
  phase_models:
    - states: 3
      files: [../models/ar10_3_thumb.json, ../models/ar10_3_index.json, ../models/ar10_3_middle.json]
