# References of the shunt converter's AC/DC voltage regulator.

builtin_interfaces/Time stamp   # simulated time
string device                   # UPFC name
float64 v_bus_ref               # pu, AC bus voltage reference at the shunt converter
float64 vdc_ref                 # pu, DC-link voltage reference
