# Lockstep tick from the coordinator. Round k advances every node from t_ns to t_ns + dt_ns using the
# inputs other nodes published at the end of round k-1 (a Jacobi schedule: every node of round k reads
# only round k-1 data), so the numbers do not depend on process scheduling.
std_msgs/Header header          # stamp: simulation time at the start of the round (t_ns)
uint64 step                     # round index k, 0-based [-]
int64 t_ns                      # simulation time at the start of the round [ns]
int64 dt_ns                     # communication (exchange) step [ns]
DriverCommand command           # the driver command in force at the lead locomotive during this round
bool stop                       # true: no physics this round; nodes exit after acknowledging
