# The connector stage of the three-branch harness (§3.4.1–3.4.2) as
# place_3branch.yaml, with a compliant push: the arm gives 0.5 mm sideways per
# newton of side force while it inserts, so a chamfer guides the housing in
# (the uncertainty-aware insertion the thesis's conclusion asks for).
tactree: 1
name: place-3branch-compliant
cell: cells/harness_3branch.yaml
include: [lib/harness_ops.yaml]

tree:
  sequence:
    - use: place_with_recovery
      name: Place MO6 connector
      with: {connector: MO6, threshold: 0.30, compliance: 0.5}
    - use: place_with_recovery
      name: Place LU11 connector
      with: {connector: LU11, threshold: 0.20, compliance: 0.5}
    - use: place_with_recovery
      name: Place LU10 connector
      with: {connector: LU10, threshold: 0.25, compliance: 0.5}
