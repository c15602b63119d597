# Lockstep tick from the coordinator. Round k advances every node from state k (t_ns) to state k+1
# (t_ns + dt_ns) reading only the state-k outputs of the other nodes (a Jacobi schedule), so the numbers
# do not depend on process scheduling. On round 0 every node first publishes its initial state 0.
std_msgs/Header header          # stamp: simulation time at the start of the round (t_ns)
uint64 step                     # round index k, 0-based [-]
int64 t_ns                      # simulation time at the start of the round [ns]
int64 dt_ns                     # communication (exchange) step [ns]
DriverCommand command           # the driver command in force at the lead locomotive during this round
bool stop                       # true: the run is over (no physics this round); every node exits
string status                   # with stop: "completed", or "failed: <reason naming the node>" / "interrupted: ..."
