name: two_machine_line_open
description: Line L1 opened at 0.5 s without a fault; UPFC commands frozen.
case: two_machine
duration: 10.0
decimation: 10
events:
  - {time: 0.5, kind: open_line, line: L1}
