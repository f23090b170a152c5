# The fixed hand–object experiment of thesis §5.4.2 on the simulated AR10: the simulated operator, feeling only
# the two-motor band encoding, grasps the hung ball to 1.0, 1.5 and 2.0 N on the thumb in a row, each held
# ± 0.1 N for 5 s, with the 3-state HMM-modulated shared autonomy (gains 4 → 1, bench/gain_design.py).
# Constant-gain baseline: --var controller=constant_gain; 2 or 4 states: --var states=2. The phase models were
# trained at 100 Hz: run with --rate 100 (50 Hz works too, a forward step per two samples, but the operator then
# acts at 50 Hz). The seed picks the operator (seed mod 10): `tactree bench … --trials 10 --rate 100` meets all ten.
# The run log carries the loop (/hand/grasp: strength, σ, gains, RI) and the phase posteriors (/hand/<finger>/phase).
tactree: 1
name: hitl-ar10-fixed-object
cell: cells/ar10_fixed_object.yaml
vars:
  controller: shared_autonomy
  states: 3

tree:
  sequence:
    - skill: grasp_hmm_gain
      name: Grasp to 1.0 N
      controller: ${controller}
      states: ${states}
      target: 1.0
      timeout: 60s
    - skill: grasp_hmm_gain
      name: Grasp to 1.5 N
      controller: ${controller}
      states: ${states}
      target: 1.5
      timeout: 60s
    - skill: grasp_hmm_gain
      name: Grasp to 2.0 N
      controller: ${controller}
      states: ${states}
      target: 2.0
      max_force: 3.5
      timeout: 60s
