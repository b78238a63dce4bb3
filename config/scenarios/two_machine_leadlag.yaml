name: two_machine_leadlag
description: >-
  The conventional scheme on the fault of two_machine_fault: AC/DC regulator from t = 0
  and the lead-lag damper on m_SR from t = 0 (its case preset: tuned_two_machine when
  the tuning tool has written it, else hand_tuned_two_machine).
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
  - {time: 0.65, kind: clear, line: L1, open_line: true}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0}
  - {type: lead_lag_damper, name: damper, machine: G1, start: 0.0}
