# Controllable end-of-train device and tail charging device at the end of a round.
std_msgs/Header header          # stamp: simulation time at the end of the round
uint64 step                     # round index k [-]
uint16 vehicle                  # vehicle number the devices sit on (the last wagon) [-]
float64 exhaust_area_m2         # effective open area of the EOT exhaust valve [m^2]
float64 charger_supply_pressure_pa  # absolute pressure of the tail charger's supply [Pa]
float64 charger_supply_temperature_k # temperature of that supply [K]
float64 charger_area_m2         # effective open area of the tail charger's feed [m^2]
bool exhaust_open               # the EOT exhaust is open [-]
bool charger_active             # the tail charger is feeding the pipe [-]
