# The gain effect analysis of thesis §5.5.4 on the simulated AR10: no operator; the constant speed reference
# σ = 0.1 closes under the band and opens over it, and the 3-state shared autonomy turns it into joint velocities
# with gains from k_max (first phase) to k_min (last). Each target 1.0 / 1.5 / 2.0 N ± 0.1 must be held 5 s.
# Sweep the gains with --var, as the thesis (k_max 1 … 3 at k_min 0.1; k_min 0.001 … 2 at k_max 2):
#   tactree run task_specs/gain_effect_ar10.yaml --rate 100 --var k_min=0.1 --var k_max=3
tactree: 1
name: gain-effect-ar10
cell: cells/ar10_fixed_object.yaml
vars:
  k_min: 0.1
  k_max: 2.0
  speed: 0.1

tree:
  sequence:
    - skill: grasp_hmm_gain
      name: Reference to 1.0 N
      reference_speed: ${speed}
      k_min: ${k_min}
      k_max: ${k_max}
      target: 1.0
      timeout: 120s
    - skill: grasp_hmm_gain
      name: Reference to 1.5 N
      reference_speed: ${speed}
      k_min: ${k_min}
      k_max: ${k_max}
      target: 1.5
      timeout: 120s
    - skill: grasp_hmm_gain
      name: Reference to 2.0 N
      reference_speed: ${speed}
      k_min: ${k_min}
      k_max: ${k_max}
      target: 2.0
      timeout: 120s
