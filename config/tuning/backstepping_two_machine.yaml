name: backstepping_two_machine
description: >-
  The backstepping constants of the hybrid scheme (Kd, KT, KS; thesis ch. 5-6 uses 0.1,
  0.2, 90) tuned on the nonlinear response of 3 fault locations x 4 operating points of
  G1 (12 runs of 5 s per candidate). The damper starts at each fault's clearing (its
  model has no fault); regulator and estimator from t = 0.
scenario: two_machine_hybrid
controller: damper
starts: {damper: clearing}
# Rates of the error dynamics [x1, z1, z2] (docs/controllers.md), 1/s. Box widened from
# Kd <= 5, KT <= 10, KS <= 300 (the 12-evaluation optimum sat in the top tenth of Kd,
# 4.81, and near the top of KS, 283). Physical limits: the law integrates r3 by forward
# Euler at Ts = 1 ms; its fastest mode (about -KS) is stable for KS Ts < 2 and has one
# sample per time constant at KS Ts = 1, so KS <= 1000 1/s. Kd and KT have no such limit
# below that; 20 1/s (3x the 6.3 rad/s of the 1 Hz swing) is a choice. Whatever the
# gains ask, |m_SR| <= m_max = 1 (the law stops integrating at the limit), so a gain
# that asks for more is not applied as designed and pays in the cost's |m_SR| term.
parameters:
  Kd: [0.05, 20.0]    # 1/s
  KT: [0.05, 20.0]    # 1/s
  KS: [10.0, 1000.0]  # 1/s
x0: nonlinear_two_machine   # the previous optimum is one member of the first population
popsize: 2                  # candidates a generation per tuned parameter
preset: nonlinear_two_machine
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
budget: 48   # 8 generations of 6. One evaluation = 12 runs of 5 s, about 45 s of one idle core
             # (measured 2026-12-20 04:18, idle machine); with --processes 2, about 18 min
seed: 1
