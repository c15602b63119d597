# The EOT device's and tail charger's states for a window of consecutive states, sent once per lockstep
# window to the brake sub-model holding the tail.
std_msgs/Header header          # stamp: simulation time of the first element's state
EotState[] states               # consecutive states, oldest first
