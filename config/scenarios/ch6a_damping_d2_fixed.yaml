name: ch6a_damping_d2_fixed
description: >-
  Issue 15 "make the estimator matter", two-machine side: the plant's G1 has D1 = 2 pu
  (psi2 = -D/M = -0.2 1/s in the centre-of-inertia frame of the damper) while the
  backstepping damper assumes psi2 = 0 (no estimator), on the fault of
  two_machine_hybrid. Compare with ch6a_damping_d2_adaptive (the hybrid scheme: the
  estimator feeds psi2_hat). Change (issue 15): the damper uses the preset
  nonlinear_two_machine (tuned on the fault set: upfc-ros tune --spec
  backstepping_two_machine; its values and how they were found are in the preset's file)
  instead of the thesis constants, whose -0.056 1/s error mode (18 s time constant,
  measured on this fault) left both runs unsettled on the 10 s record, so that the
  comparison measured the creep and not the estimator.
case: two_machine
case_overrides: {damping: {G1: 2.0}}
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
  - {time: 0.65, kind: clear, line: L1, open_line: true}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0}
  - {type: backstepping_damper, name: damper, machine: G1, preset: nonlinear_two_machine, start: 0.65}
