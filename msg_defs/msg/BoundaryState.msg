# The brake-pipe state at one side of an interface between two brake sub-models: the state of the
# sub-model's own cell next to the interface, which the neighbour mirrors in its ghost cell.
uint16 interface                # interface index i: between sub-model i and sub-model i+1 (1-based) [-]
float64 pressure_pa             # absolute static pressure of the cell next to the interface [Pa]
float64 temperature_k           # static temperature of that cell [K]
float64 velocity_m_s            # flow velocity of that cell, positive towards the rear of the train [m/s]
float64 mass_flux_kg            # air mass that crossed the interface towards the rear during the round [kg]
