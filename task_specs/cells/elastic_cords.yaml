# The elastic-cord cell of thesis §2.3 in simulation: a UR5e at the origin, tool down, with a wrist F/T sensor, and
# elastic cords (zero-rest-length springs) between fixed frames and its flange. The thesis used a Panda and real
# cords whose stiffness it does not give; these anchors and stiffnesses are ours, chosen so that the straight paths
# of the three experiments meet forces of the thesis's range (4.5–5.3 N on one cord, 9 N on two; first-generation
# fitness ≈ 9.8 / 9.8 / 11.3 against Table 2.3's 9.94 / 9.61 / 11.15). The two-cord setup hooks softer cords to
# the same two frames.
tactree_cell: 1
name: elastic_cords
cords:
  vertical:        {anchor: [0.90, 0.13, 0.30], stiffness: 15}    # on the vertical frame, behind the path
  horizontal:      {anchor: [0.80, 0.00, 0.35], stiffness: 15}    # on the horizontal frame, beside the path
  vertical_soft:   {anchor: [0.90, 0.13, 0.30], stiffness: 10}
  horizontal_soft: {anchor: [0.80, 0.00, 0.35], stiffness: 10}
