# 4 of 5 demonstrations, 30 states (tactree teach)
tactree: 1
name: pbd-reproduce
cell: cell.yaml
tree:
  skill: gmr_motion
  name: Reproduce the demonstrated pick-and-place
  model: pick_and_place
