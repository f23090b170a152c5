# 4 of 5 demonstrations, 30 states (tactree teach); the thinner block of Fig. 6.9c
tactree: 1
name: pbd-reproduce-thin-block
cell: cell_thin_block.yaml
tree:
  skill: gmr_motion
  name: Reproduce the demonstrated pick-and-place
  model: pick_and_place
