# Lockstep tick from the coordinator: it grants a window of `rounds` rounds, k = step .. step+rounds-1.
# Round k advances every node from state k (t = k dt_ns) to state k+1, reading only the state-k outputs
# of the other nodes (a Jacobi schedule), so the numbers do not depend on process scheduling. Every node
# acknowledges the window's last round; the next window is granted when all have. On the first window
# every node first publishes its initial state 0.
std_msgs/Header header          # stamp: simulation time at the start of the round (t_ns)
uint64 step                     # index of the window's first round k, 0-based [-]
uint32 rounds                   # rounds in the window (>= 1; 0 with stop) [-]
int64 t_ns                      # simulation time at the start of the window's first round [ns]
int64 dt_ns                     # communication (exchange) step [ns]
DriverCommand command           # the driver command in force at the lead locomotive in every round of the window
bool stop                       # true: the run is over (no physics this round); every node exits
string status                   # with stop: "completed", or "failed: <reason naming the node>" / "interrupted: ..."
