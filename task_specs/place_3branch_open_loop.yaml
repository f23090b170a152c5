# The connector stage of the three-branch harness as the thesis ran it
# (§3.4.1–3.4.2): each insertion ends when the tactile indicator passes its
# threshold, with no check that the tabs latched and no recovery. Compare
# with place_3branch.yaml in a campaign (docs/benchmarks.md).
tactree: 1
name: place-3branch-open-loop
cell: cells/harness_3branch.yaml

tree:
  sequence:
    - skill: place_connector
      name: Place MO6 connector
      connector: MO6
      indicator_threshold: 0.30
      verify: false
      timeout: 40s
    - skill: place_connector
      name: Place LU11 connector
      connector: LU11
      indicator_threshold: 0.20
      verify: false
      timeout: 40s
    - skill: place_connector
      name: Place LU10 connector
      connector: LU10
      indicator_threshold: 0.25
      verify: false
      timeout: 40s
