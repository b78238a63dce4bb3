name: two_machine_hybrid
description: >-
  The project's default scenario: the thesis's hybrid scheme (chapter 6) on the fault of
  two_machine_fault (three-phase fault on L1 at 95 % toward B4 at 0.5 s, cleared at
  0.65 s by opening L1). AC/DC regulator of the shunt converter and the damping
  estimator from t = 0; backstepping damper on m_SR (machine G1) from clearing.
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
  - {time: 0.65, kind: clear, line: L1, open_line: true}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0}
  - {type: parameter_estimator, name: estimator, machine: G1, start: 0.0}
  - {type: backstepping_damper, name: damper, machine: G1, start: 0.65}
