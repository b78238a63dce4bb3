name: two_machine_vdc_step
description: >-
  Thesis Fig. 6.5: the AC/DC regulator's DC-voltage reference steps by +12.5 % at 0.5 s
  (10.0 -> 11.25 pu); the bus-voltage reference stays at its operating-point value.
case: two_machine
duration: 3.0
decimation: 1
references:
  - {time: 0.5, device: UPFC1, vdc_ref: 11.25}
controllers:
  - {type: ac_dc_regulator, name: regulator, start: 0.0}
