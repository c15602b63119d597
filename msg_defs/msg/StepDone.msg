# A node's acknowledgement that it finished round `step` and published its state step+1.
uint64 STEP_READY=18446744073709551615  # step value of the one-off message: all my publishers have matched
std_msgs/Header header          # stamp: simulation time at the end of the round
uint64 step                     # round index k [-]
string node                     # the node's name
float64 compute_s               # wall time spent in the physics core in this round [s] (profiling, not simulation)
float64 wait_s                  # wall time from receiving the tick to having every input of the round [s] (profiling)
