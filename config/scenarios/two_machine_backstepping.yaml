name: two_machine_backstepping
description: >-
  Backstepping damper alone (no estimator: psi2_hat = 0) with the AC/DC regulator, on the
  fault of two_machine_fault; the damper starts at clearing (0.65 s).
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
  - {time: 0.65, kind: clear, line: L1, open_line: true}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0}
  - {type: backstepping_damper, name: damper, machine: G1, start: 0.65}
