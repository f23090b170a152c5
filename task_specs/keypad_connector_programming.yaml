# The baseline interface the thesis's case study lacks (§4.4): the same connector programming as
# hitl_connector_programming.yaml, through a teach pendant instead of the sEMG bracelets. The operator steps
# through the picking options with the pendant's left and right keys and chooses one with confirm (State 1), then
# jogs the connector toward its holder with the forward and back keys at the pendant's jog speed and presses
# confirm where it should stop (State 3). Nothing is trained, so there are no States 2 and 4 and no retraining;
# the program written is the same kind of task spec.
#   tactree run task_specs/keypad_connector_programming.yaml --seed 3 --var program=programmed.yaml
#   tactree run programmed.yaml
tactree: 1
name: keypad-connector-programming
cell: cells/hitl_connector_bench.yaml
vars:
  program: programmed_connector.yaml
  jog_speed: 4cm/s

tree:
  sequence:
    - skill: hitl_pick_sequence
      name: "State 1: picking sequence (pendant)"
      input: keypad
    - skill: hitl_perform_trajectory
      name: "State 3: jogging the carry (pendant)"
      input: keypad
      speed: ${jog_speed}
    - skill: write_program
      name: Write the program
      to: ${program}
      session: keypad-connector-programming
