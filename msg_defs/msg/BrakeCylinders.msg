# Brake-cylinder pressures of one brake sub-model's wagons for a window of consecutive states, sent once
# per lockstep window to the dynamics node (which reads row s at its round s). Wagons are numbered 1..216
# from the front (locomotives not counted); element j of a row is wagon first_wagon + j.
std_msgs/Header header          # stamp: simulation time of the first row's state
uint64 first_step               # state index of row 0 (the state at t = first_step * dt_ns) [-]
uint16 submodel                 # sub-model index, 1-based [-]
uint32 first_wagon              # wagon number of element 0 of each row, 1-based [-]
uint32 wagons                   # elements per row [-]
float64[] brake_cylinder_pa     # rows of brake-cylinder pressure, gauge, state after state [Pa]
