name: two_machine_fault
description: >-
  Thesis disturbance (Figs. 5.x, 6.x): three-phase fault on line L1 near bus 4 (95 % of
  the way from B3) at 0.5 s, cleared after 0.15 s by opening L1. UPFC commands frozen at
  their operating-point values (no damping control).
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L1, fraction: 0.95}
  - {time: 0.65, kind: clear, line: L1, open_line: true}
