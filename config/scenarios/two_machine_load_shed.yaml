name: two_machine_load_shed
description: The load at bus 3 (0.3 + j0.2 pu) is dropped at 0.5 s; UPFC commands frozen.
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: load_shed, bus: B3}
