name: two_machine_vref_step
description: >-
  Thesis Fig. 6.3: the AC/DC regulator's bus-voltage reference steps from 1.018 to
  1.0 pu at 0.5 s. The power flow gives V(B3) = 1.0177 pu; the regulator starts at 0 s
  with its reference parameter at 1.018 pu, so the step is the thesis's (the 0.0003 pu
  offset from the power flow settles long before 0.5 s).
case: two_machine
duration: 3.0
decimation: 1
references:
  - {time: 0.5, device: UPFC1, v_bus_ref: 1.0}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0, params: {v_bus_ref: 1.018}}
