# The locomotive brake valves' states for a window of consecutive states (state indices in each element),
# sent once per lockstep window to the brake sub-models that hold a locomotive's port and to the dynamics.
std_msgs/Header header          # stamp: simulation time of the first element's state
LocoState[] states              # consecutive states, oldest first
