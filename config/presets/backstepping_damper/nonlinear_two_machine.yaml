# backstepping_two_machine: budget 48 evaluations = population 6 (2 x 3 parameters) x 8
# generations; ran 8 complete generations, 48 evaluations; final cost 3.876; parameters
# at a bound: none (none in the outer 5 % of its range). Wall time 1772 s.
source: 'upfc-ros tune --spec backstepping_two_machine.yaml (upfc_ros/control/fault_set_tuning.py):
  differential evolution on the nonlinear response, seed 1, first population seeded with preset
  nonlinear_two_machine; budget 48 evaluations = population 6 (2 x 3 parameters) x 8 generations;
  ran 8 complete generations, 48 evaluations; final cost 3.876; parameters at a bound: none
  (none in the outer 5 % of its range); 12 runs of 5 s per evaluation; every candidate in
  the .history.csv beside this file'
notes: 'Fault set: L1 near B4, opened after 150 ms; L1 near B3, opened after 100 ms; B4, 4
  cycles, no line opened; G1 at P = 0.2, 0.5, 1, 1.2 pu; scenario two_machine_hybrid, entry
  damper. Ranges: Kd in [0.05, 20], KT in [0.05, 20], KS in [10, 1000]. Before (scenario''s
  own parameters): settling 4.39 s mean / 4.43 s worst, |first swing| 16.63 / 39.72 deg, peak
  |m_SR| 0.119 / 0.206, 0 lost; tuned: settling 0.93 s mean / 0.94 s worst, |first swing|
  14.23 / 34.21 deg, peak |m_SR| 0.152 / 0.261, 0 lost (cost 7.244 -> 3.876).'
l3_min: 0.001
frame: auto
Kd: 8.536619
KT: 2.336797
KS: 403.182516
