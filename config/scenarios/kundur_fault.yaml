name: kundur_fault
description: >-
  Thesis 6.3C: three-phase fault at bus 9 at 0.5 s for 100 ms, cleared by opening circuit
  a of line 8-9. UPFC (bus 7, tie 7-8a) frozen.
case: kundur_two_area
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: fault, bus: B9}
  - {time: 0.6, kind: clear, bus: B9, line: L8-9a, open_line: true}
