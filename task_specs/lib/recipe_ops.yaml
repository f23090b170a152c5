# Reusable steps of the recipe tasks (thesis §5.4, §6.3.4) on the wearable AR10 (cell ar10_kitchen): each grasps
# at a named level — LOW, MEDIUM or HIGH, felt on one motor whose duty is the grip over 2.5 N (Eq. 6.11) — with
# the shared autonomy of `controller` and the phase models of `states` on `observation`; `k_max` is the gain of
# free motion (and the constant gain). No numbers reach the operator: they squeeze until the vibration feels like
# the level. While an object is carried or worked on, a grip fallen under `floor` fails the step (it slipped out).
tactree: 1
name: recipe-ops

subtrees:
  # Grasp what the hand is round at a level; `grip` is the grip it settled at (the skill's figures).
  # (The skill sits in a sequence of one: its own `params:` would clash with the subtree's.)
  grasp_at:
    params: {level: null, what: null, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - skill: grasp_hmm_gain
        name: Grip ${what} ${level}
        params: {controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}", level: "${level}", hold: 1s,
                 full_scale: 2.5}   # the AR10's thumb reaches about 2.5 N on these objects at full closure
        timeout: 60s

  # Unscrew the jar's lid (a quarter turn of the forearm) and put it aside; `carry` is the level it is carried at.
  open_jar:
    params: {grip: null, carry: null, floor: 0.2, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - {skill: reach, name: Over the lid, to: object, object: jar, height: 8cm}
      - {skill: reach, name: Round the lid, to: object, object: jar, height: 5mm, speed: 0.15, tolerance: 2mm}   # fingertips on the lid, not the jar
      - use: grasp_at
        with: {level: "${grip}", what: the lid, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - {skill: turn, name: Unscrew, axis: z, angle: 120, speed: 60}   # a quarter turn frees the lid; the hand turns on past it, the fingers giving a little
      - use: grasp_at
        with: {level: "${carry}", what: the lid to carry, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - sequence:
          - {skill: reach, name: Lift the lid, to: object, object: jar, height: 6cm, speed: 0.15}
          - {skill: reach, name: Lid aside, to: place, object: jar, height: 2cm}
        name: Carry the lid
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - {skill: open_hand, name: Let go of the lid}
      - {skill: reach, name: Up from the lid, to: place, object: jar, height: 10cm}
      - {skill: turn, name: Turn back, axis: z, angle: -120, speed: 90}

  # Pick the ball and drop it into the open jar.
  ball_into_jar:
    params: {grip: null, floor: 0.05, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - {skill: reach, name: Over the ball, to: object, object: ball, height: 8cm}
      - {skill: reach, name: Round the ball, to: object, object: ball, height: 5mm, speed: 0.15, tolerance: 2mm}
      - use: grasp_at
        with: {level: "${grip}", what: the ball, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - sequence:
          - {skill: reach, name: Lift the ball, to: object, object: ball, height: 10cm, speed: 0.15}
          - {skill: reach, name: Over the jar, to: place, object: ball, height: 11.5cm}
        name: Carry the ball
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - {skill: open_hand, name: Drop the ball in}
      - {skill: reach, name: Up from the jar, to: place, object: ball, height: 18cm}

  # Hold the bottle at `hold` while the free hand unscrews its cap, then at `pour` lift it, pour it into the jar
  # and put it back.
  pour_bottle:
    params: {hold: null, pour: null, floor: 0.2, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - {skill: reach, name: Over the bottle, to: object, object: bottle, height: 8cm}
      - {skill: reach, name: Round the bottle, to: object, object: bottle, speed: 0.15, tolerance: 2mm}
      - use: grasp_at
        with: {level: "${hold}", what: the bottle, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - skill: free_hand
        name: Unscrew the cap
        action: unscrew_cap
        object: bottle
        duration: 2s
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - use: grasp_at
        with: {level: "${pour}", what: the bottle, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - sequence:
          - {skill: reach, name: Lift the bottle, to: object, object: bottle, height: 12cm, speed: 0.15}
          - {skill: reach, name: Bottle over the jar, to: place, object: bottle, height: 12.5cm}   # its bottom clears the jar
          - {skill: turn, name: Tilt to pour, axis: x, angle: 80, speed: 60}
          - {skill: wait, name: Pour, duration: 3s}
          - {skill: turn, name: Upright, axis: x, angle: -80, speed: 60}
          - {skill: reach, name: Bottle back, to: object, object: bottle, height: 12cm}
          - {skill: reach, name: Put the bottle down, to: object, object: bottle, height: 5mm, speed: 0.15}
        name: Pour into the jar
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - {skill: open_hand, name: Let go of the bottle}
      - {skill: reach, name: Up from the bottle, to: object, object: bottle, height: 10cm}

  # Hold the glass at `hold` while the free hand pours the jar into it, then at `deliver` carry it to its place
  # (the person it is handed to) and let go.
  deliver_glass:
    params: {hold: null, deliver: null, floor: 0.1, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - {skill: reach, name: Over the glass, to: object, object: glass, height: 8cm}
      - {skill: reach, name: Round the glass, to: object, object: glass, speed: 0.15, tolerance: 2mm}
      - use: grasp_at
        with: {level: "${hold}", what: the glass, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - skill: free_hand
        name: Pour the jar into the glass
        action: pour_into
        object: glass
        duration: 3s
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - use: grasp_at
        with: {level: "${deliver}", what: the glass to deliver, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - sequence:
          - {skill: reach, name: Lift the glass, to: object, object: glass, height: 8cm, speed: 0.15}
          - {skill: reach, name: Hand the glass over, to: place, object: glass, height: 8cm}
          - {skill: reach, name: Glass down, to: place, object: glass, height: 5mm, speed: 0.15}
        name: Deliver the glass
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - {skill: open_hand, name: Let go of the glass}
      - {skill: reach, name: Up from the glass, to: place, object: glass, height: 10cm}

  # Grasp the glass at `grip`, lift it a little and put it back (§6.3.4's last step).
  lift_glass:
    params: {grip: null, floor: 0.1, controller: shared_autonomy, states: 3, observation: tactile, k_max: 4}
    sequence:
      - {skill: reach, name: Over the glass, to: object, object: glass, height: 8cm}
      - {skill: reach, name: Round the glass, to: object, object: glass, speed: 0.15, tolerance: 2mm}
      - use: grasp_at
        with: {level: "${grip}", what: the glass, controller: "${controller}", states: "${states}", observation: "${observation}", k_max: "${k_max}"}
      - sequence:
          - {skill: reach, name: Lift the glass, to: object, object: glass, height: 5cm, speed: 0.15}
          - {skill: reach, name: Glass back down, to: object, object: glass, height: 5mm, speed: 0.15}
        name: Lift the glass
        hold: [{condition: grip_force_above, limit: "${floor}", debounce: 0.2s}]
      - {skill: open_hand, name: Let go of the glass}
      - {skill: reach, name: Up from the glass, to: object, object: glass, height: 10cm}
