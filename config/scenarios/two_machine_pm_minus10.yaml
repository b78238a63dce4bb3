name: two_machine_pm_minus10
description: Mechanical power of G1 reduced by 10 % at 0.5 s; UPFC commands frozen.
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: pm_step, machine: G1, scale: 0.9}
