name: backstepping_two_machine_t0
description: >-
  The backstepping constants of the hybrid scheme (Kd, KT, KS; thesis ch. 5-6 uses 0.1,
  0.2, 90) tuned on the nonlinear response of 3 fault locations x 4 operating points of
  G1 (12 runs of 5 s per candidate). The damper runs from t = 0, as the lead-lag does
  (the thesis starts it at clearing: backstepping_two_machine): during the fault its model
  (which has no fault) is wrong, but its feedback acts on the measured states; regulator
  and estimator from t = 0.
scenario: two_machine_hybrid
controller: damper
starts: {damper: 0.0}
# Rates of the error dynamics [x1, z1, z2] (docs/controllers.md), 1/s; the box of
# backstepping_two_machine (limits stated there), with KS down to 0.5 1/s: the
# 12-evaluation optimum of the first box, [10, 300], sat at its lower bound (10.003).
parameters:
  Kd: [0.05, 20.0]    # 1/s
  KT: [0.05, 20.0]    # 1/s
  KS: [0.5, 1000.0]   # 1/s
x0: nonlinear_two_machine_t0   # the previous optimum is one member of the first population
popsize: 2                     # candidates a generation per tuned parameter
preset: nonlinear_two_machine_t0
operating_points: {machine: G1, p: [0.2, 0.5, 1.0, 1.2]}
faults:
  - name: L1 near B4, opened after 150 ms
    events:
      - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
      - {time: 0.65, kind: clear, line: L1, open_line: true}
  - name: L1 near B3, opened after 100 ms
    events:
      - {time: 0.5, kind: fault, line: L1, fraction: 0.05}
      - {time: 0.6, kind: clear, line: L1, open_line: true}
  - name: B4, 4 cycles, no line opened
    events:
      - {time: 0.5, kind: fault, bus: B4}
      - {time: 0.5667, kind: clear, bus: B4}
objective:
  settling_s: {weight: 1.0, scale: 1.0}         # s after clearing
  first_swing_deg: {weight: 1.0, scale: 10.0}   # |first swing| of delta12
  peak_m_sr: {weight: 1.0, scale: 0.1}          # largest |m_SR| change
duration: 5.0
budget: 36   # 6 generations of 6 (12 runs of 5 s each, about 45 s of one idle core)
seed: 1
