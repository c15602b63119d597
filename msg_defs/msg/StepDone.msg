# A node's acknowledgement that it finished round `step` and published its outputs of that round.
std_msgs/Header header          # stamp: simulation time at the end of the round
uint64 step                     # round index k [-]
string node                     # the node's name
float64 compute_s               # wall time spent in the physics core in this round [s] (profiling, not simulation)
float64 wait_s                  # wall time from receiving the tick to having every input of the round [s] (profiling)
