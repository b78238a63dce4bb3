name: lead_lag_two_machine
description: >-
  The lead-lag damper (the fair-fight rival of backstepping_two_machine) tuned on the
  same fault set: gain, washout and one lead-lag stage, from hand_tuned_two_machine
  (input w1 - w2, TD = 0.01 s, second stage dropped); regulator from t = 0.
scenario: two_machine_leadlag
controller: damper
base_preset: hand_tuned_two_machine
parameters:
  K: [-40.0, 0.0]     # pu m_SR per pu speed (negative damps on two_machine, docs/controllers.md)
  T1: [0.01, 2.0]     # s (widened from 1 s: the 16-evaluation optimum sat at 0.91)
  T2: [0.01, 2.0]     # s; corners 1/(2 pi T) from 0.08 Hz up: the lead stays a lead about the 1 Hz swing
# The washout is held, not tuned: on the w1 - w2 input (zero at every equilibrium) it only
# has to pass the 1 Hz swing, and any Tw above a few seconds does (gain at 1 Hz 0.9993 at
# Tw = 4.4 s, 0.9999 at 10 s). The cost is flat in it: the DE run with Tw in [1, 10] s
# (2026-12-20, 48 evaluations; nonlinear_two_machine_tw_tuned.history.csv beside the preset)
# ended at Tw = 9.97 s, its ten best candidates spanning Tw
# 4.4-10 s within 4 % of cost. 10 s, the usual PSS washout, is held.
held: {Tw: 10.0}    # s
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
budget: 48   # 8 generations of 6. One evaluation = 12 runs of 5 s, about 28 s of one idle core
             # (measured 2026-12-20, idle machine); with --processes 2, about 11 min
seed: 1
