# A node's acknowledgement that it finished round `step` (the last of a window) and published its state step+1.
uint64 STEP_READY=18446744073709551615  # step value of the one-off message: all my publishers have matched
std_msgs/Header header          # stamp: simulation time at the end of the round
uint64 step                     # round index k [-]
string node                     # the node's name
float64 compute_s               # CPU time (this node's executor thread) of the window's computation: messages to core types, physics, back [s] (profiling)
float64 wait_s                  # wall time from receiving the tick to the window's end, less compute and publish CPU [s] (profiling)
float64 physics_s               # CPU time (executor thread) inside the physics core alone in this window [s] (profiling)
float64 publish_s               # CPU time (executor thread) publishing this window's outputs (serialization, DDS write) [s] (profiling)
float64 cpu_s                   # CPU time of this node's process since its previous acknowledgement [s] (profiling)
