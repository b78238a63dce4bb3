# A controller's command to the plant, answering one published GridState.

builtin_interfaces/Time stamp   # simulated time of the state answered
string source                   # name of the sending controller (owner of the channels it sets)
uint64 answers_step             # GridState.step this command answers
DeviceCommand[] devices         # one entry per commanded UPFC
