# Reusable pieces of the harness task, included by the shipped specs.
tactree: 1
name: harness-ops

subtrees:
  # Insert a connector; if it does not latch (the indicator stays low, or it
  # rose on a tab edge and the pull test lifts the housing freely), search for
  # the seat around the nominal pose with the connector still in hand.
  # `compliance` (mm of sideways give per newton of side force while pushing;
  # 0: a stiff arm, as the thesis's) lets a chamfer guide the housing in.
  place_with_recovery:
    params: {connector: null, threshold: 0.20, compliance: 0}
    selector:
      - skill: place_connector
        name: Insert ${connector}
        connector: ${connector}
        vel_max: -0.01
        indicator_threshold: ${threshold}
        compliance: ${compliance}
        timeout: 40s
      - skill: insert_connector
        name: Search seat of ${connector}
        connector: ${connector}
        vel_max: -0.01
        indicator_threshold: ${threshold}
        compliance: ${compliance}
        search_step: 1.5mm
        search_rings: 2
        recovery: true
        timeout: 120s

  # Route grasped wires through clips, then push them into the clips.
  route_branch:
    params: [pick_from, clips, sides]
    sequence:
      - skill: route
        name: Route ${pick_from} wires
        pick_from: ${pick_from}
        clips: ${clips}
        up_hole: true
        offset: [0.0, 0.08, 0.0]
        rotation: [10deg, 0deg, 0deg]
        hold:
          - condition: force_below
            limit: 28N
      - skill: push_down
        name: Push ${pick_from} wires down
        clips: ${clips}
        side: ${sides}
