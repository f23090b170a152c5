# Reusable pieces of the harness task, included by the shipped specs.
tactree: 1
name: harness-ops

subtrees:
  # Insert a connector; if the tactile indicator does not rise, try again
  # slower and with a longer travel (a first, simple recovery).
  place_with_recovery:
    params: {connector: null, threshold: 0.20}
    selector:
      - skill: place_connector
        name: Insert ${connector}
        connector: ${connector}
        vel_max: -0.01
        indicator_threshold: ${threshold}
        timeout: 30s
      - skill: place_connector
        name: Re-insert ${connector} slower
        connector: ${connector}
        vel_max: -0.005
        max_travel: 25mm
        indicator_threshold: ${threshold}
        retry: 1
        timeout: 40s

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
