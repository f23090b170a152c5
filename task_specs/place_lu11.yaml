# The smallest simulated task: pick the LU11 branch from the warehouse and
# lock its connector in its holder, watching the tactile indicator (§3.4.1).
tactree: 1
name: place-lu11
cell: cells/harness_3branch.yaml

tree:
  sequence:
    - skill: place_connector
      name: Place LU11 connector
      connector: LU11
      vel_max: 0.01
      indicator_threshold: 0.20
      timeout: 40s
