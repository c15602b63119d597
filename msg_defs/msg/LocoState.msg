# Locomotive brake valves (DK-2) and traction of the lead and remote locomotives, at the end of a round.
# Arrays have one element per locomotive, front to rear.
std_msgs/Header header          # stamp: simulation time at the end of the round
uint64 step                     # round index k [-]
uint16[] vehicle                # vehicle numbers of the locomotives (1 = lead) [-]
float64[] equalizing_reservoir_pa  # equalizing reservoir pressure, gauge [Pa]
float64[] supply_pressure_pa    # absolute pressure of the air the relay valve charges from (main reservoir) [Pa]
float64[] supply_temperature_k  # temperature of that air [K]
float64[] charge_area_m2        # effective open area of the relay valve's charging path [m^2]
float64[] exhaust_area_m2       # effective open area of the relay valve's (and emergency) exhaust path [m^2]
uint8[] handle                  # handle position each locomotive is acting on (DriverCommand.HANDLE_*) [-]
float64[] traction_demand       # traction demand in force, 0..1 [-]
float64[] electric_brake_demand # electric brake demand in force, 0..1 [-]
