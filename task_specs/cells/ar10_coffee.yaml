# A coffee-preparation grasp of thesis ch. 7 (Fig. 7.4) on the simulated AR10 worn on its support (the wearable
# mount of §5.4): the hand points down over a table with the coffee can, which the AR10's synergy library
# (task_specs/synergies/ar10.npz) knows as the grasp type `coffee_can`: a 60 mm can, 60 mm tall, of 100 g,
# gripped by all five fingers from above. The library's other coffee grasps are in
# tactree/experiments/grasp_types.py; this cell's object is the one the wearable table's shapes can stand.
tactree_cell: 1
name: ar10_coffee
hand:
  kind: ar10
  mount: wearable
  home: [-0.2, 0.0, 0.2]
  objects:
    coffee_can: {shape: cylinder, size: 60mm, mass: 0.1, at: [-0.2, 0.0], place: [-0.2, 0.0]}
