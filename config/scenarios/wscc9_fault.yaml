name: wscc9_fault
description: >-
  Thesis 6.3B: three-phase fault on line 4-5 near bus 4 (5 % from B4) at 0.5 s, cleared
  after 83 ms by opening line 4-5... the thesis names line 4-9, which does not exist in
  the WSCC data; line 4-5 is the line at bus 4 whose loss the system survives. UPFC frozen.
case: wscc9
duration: 5.0
decimation: 10
events:
  - {time: 0.5, kind: fault, line: L4-5, fraction: 0.05}
  - {time: 0.583, kind: clear, line: L4-5, open_line: true}
