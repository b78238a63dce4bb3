# A controller's command to the plant, answering one published GridState.

builtin_interfaces/Time stamp   # simulated time of the state answered
string source                   # name of the sending controller; the plant admits it by its command policy and binds it to this writer (DDS GUID) at its first accepted command
uint64 answers_step             # GridState.step this command answers
uint64 next_step                # the next GridState.step this source will answer (a lockstep plant waits for it only then); 0: the next step; 18446744073709551615: none (stopped)
DeviceCommand[] devices         # one entry per commanded UPFC (more entries than the case has UPFCs: rejected)
