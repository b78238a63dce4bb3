# backstepping_two_machine_t0: budget 36 evaluations = population 6 (2 x 3 parameters) x
# 6 generations; ran 6 complete generations, 36 evaluations; final cost 1003.696;
# parameters at a bound: KS in the lower 5 % of its range. Wall time 1179 s.
source: 'upfc-ros tune --spec backstepping_two_machine_t0.yaml (upfc_ros/control/fault_set_tuning.py):
  differential evolution on the nonlinear response, seed 1, first population seeded with preset
  nonlinear_two_machine_t0; budget 36 evaluations = population 6 (2 x 3 parameters) x 6 generations;
  ran 6 complete generations, 36 evaluations; final cost 1003.696; parameters at a bound:
  KS in the lower 5 % of its range; 12 runs of 5 s per evaluation; every candidate in the
  .history.csv beside this file'
notes: 'Fault set: L1 near B4, opened after 150 ms; L1 near B3, opened after 100 ms; B4, 4
  cycles, no line opened; G1 at P = 0.2, 0.5, 1, 1.2 pu; scenario two_machine_hybrid, entry
  damper. Ranges: Kd in [0.05, 20], KT in [0.05, 20], KS in [0.5, 1000]. Before (scenario''s
  own parameters): settling 4.41 s mean / 4.50 s worst, |first swing| 1.79 / 6.30 deg, peak
  |m_SR| 0.257 / 0.644, 2 lost; tuned: settling 1.07 s mean / 4.50 s worst, |first swing|
  1.66 / 5.49 deg, peak |m_SR| 0.246 / 0.639, 1 lost (cost 2007.159 -> 1003.696).'
l3_min: 0.001
frame: auto
Kd: 11.816566
KT: 5.419061
KS: 4.661942
