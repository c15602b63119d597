# A driver's command at the lead locomotive (DK-2 brake valve handle plus traction/electric brake).
# The remote (middle) locomotive repeats it after the scenario's radio lag.
uint8 HANDLE_RELEASE=0          # release/running: charge the brake pipe to the set pressure
uint8 HANDLE_SERVICE=1          # service: lower the equalizing reservoir by reduction_kpa, then hold
uint8 HANDLE_LAP=2              # lap: hold the equalizing reservoir where it is
uint8 HANDLE_EMERGENCY=3        # emergency: vent the brake pipe at the locomotives (and the EOT)

std_msgs/Header header          # stamp: simulation time at which the command was issued (sim clock)
uint8 handle                    # one of HANDLE_* [-]
float64 reduction_kpa           # service reduction below the set pressure [kPa], a pressure difference; HANDLE_SERVICE only
float64 traction_demand         # traction demand as a fraction of the maximum tractive effort, 0..1 [-]
float64 electric_brake_demand   # electric (regenerative) brake demand as a fraction of the maximum, 0..1 [-]
