# lead_lag_two_machine: budget 48 evaluations = population 6 (2 x 3 parameters) x 8
# generations; ran 8 complete generations, 48 evaluations; final cost 4.424; parameters
# at a bound: none (none in the outer 5 % of its range). Wall time 1086 s.
source: 'upfc-ros tune --spec lead_lag_two_machine.yaml (upfc_ros/control/fault_set_tuning.py):
  differential evolution on the nonlinear response, seed 1, first population seeded with preset
  nonlinear_two_machine; budget 48 evaluations = population 6 (2 x 3 parameters) x 8 generations;
  ran 8 complete generations, 48 evaluations; final cost 4.424; parameters at a bound: none
  (none in the outer 5 % of its range); 12 runs of 5 s per evaluation; every candidate in
  the .history.csv beside this file'
notes: 'Fault set: L1 near B4, opened after 150 ms; L1 near B3, opened after 100 ms; B4, 4
  cycles, no line opened; G1 at P = 0.2, 0.5, 1, 1.2 pu; scenario two_machine_leadlag, entry
  damper. Ranges: K in [-40, 0], T1 in [0.01, 2], T2 in [0.01, 2]. Before (scenario''s own
  parameters): settling 2.77 s mean / 4.40 s worst, |first swing| 16.14 / 33.43 deg, peak
  |m_SR| 0.052 / 0.110, 0 lost; tuned: settling 2.24 s mean / 2.78 s worst, |first swing|
  17.26 / 35.47 deg, peak |m_SR| 0.046 / 0.095, 0 lost (cost 4.907 -> 4.424).'
Tw: 10.0
TD: 0.01
T3: 0.0
T4: 0.0
input: w1-w2
K: -5.390381
T1: 1.155859
T2: 0.709452
