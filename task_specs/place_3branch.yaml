# The connector stage of the three-branch harness (§3.4.1–3.4.2): pick each
# branch from the warehouse and lock its connector in its holder, with the
# search recovery of lib/harness_ops.yaml when an insertion does not latch.
# Thresholds are the thesis's: 0.30 mm MO6, 0.20 mm LU11, 0.25 mm LU10.
tactree: 1
name: place-3branch
cell: cells/harness_3branch.yaml
include: [lib/harness_ops.yaml]

tree:
  sequence:
    - use: place_with_recovery
      name: Place MO6 connector
      with: {connector: MO6, threshold: 0.30}
    - use: place_with_recovery
      name: Place LU11 connector
      with: {connector: LU11, threshold: 0.20}
    - use: place_with_recovery
      name: Place LU10 connector
      with: {connector: LU10, threshold: 0.25}
