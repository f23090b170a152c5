# The elastic-cord experiments of thesis §2.3 as one tree: for each setup the cords are hooked on the flange, the
# stiffness-aware genetic planner (ch. 2, Exp-12: N = 32, C_w / C_m / C_cr = 87.5 / 9.37 / 3.12 %, T = 5,
# σ^G = 0.01) searches a path A → B, executing every candidate on a simulated arm with those cords and reading its
# wrist F/T sensor at the key points (the budget of paths below), and the arm then follows the best path.
#   tactree run task_specs/ga_elastic_cords.yaml [--var budget=500]          # the thesis's 500 paths per setup
tactree: 1
name: ga-elastic-cords
cell: cells/elastic_cords.yaml
vars:
  budget: 100
  source: sim

tree:
  sequence:
    - skill: attach_cords
      name: Hook the vertical cord
      cords: [vertical]
    - planner: plan_path_ga
      name: Plan the vertical path
      start: [0.63, 0.11, 0.13]
      end: [0.56, 0.15, 0.50]
      f_max: 12N
      budget: ${budget}
      force_source: ${source}
      cords: [vertical]
      out: vertical_path
    - skill: follow_path
      name: Follow the vertical path
      path: $vertical_path
      timeout: 30s
    - skill: attach_cords
      name: Hook the horizontal cord
      cords: [horizontal]
    - planner: plan_path_ga
      name: Plan the horizontal path
      start: [0.5, -0.25, 0.35]
      end: [0.5, 0.25, 0.35]
      f_max: 12N
      budget: ${budget}
      force_source: ${source}
      cords: [horizontal]
      out: horizontal_path
    - skill: follow_path
      name: Follow the horizontal path
      path: $horizontal_path
      timeout: 30s
    - skill: attach_cords
      name: Hook the two cords
      cords: [vertical_soft, horizontal_soft]
    - planner: plan_path_ga
      name: Plan the two-cord path
      start: [0.45, 0.20, 0.13]
      end: [0.46, 0.34, 0.43]
      f_max: 18N
      budget: ${budget}
      force_source: ${source}
      cords: [vertical_soft, horizontal_soft]
      out: two_cord_path
    - skill: follow_path
      name: Follow the two-cord path
      path: $two_cord_path
      timeout: 30s
