# The brake-pipe state at one side of an interface between two brake sub-models: the state of the
# sub-model's own two cells next to the interface: the neighbour mirrors the first in its ghost cell and uses
# the second for the ghost's MUSCL slope, so the interface face is reconstructed as in the unsplit pipe.
uint16 interface                # interface index i: between sub-model i and sub-model i+1 (1-based) [-]
float64 pressure_pa             # absolute static pressure of the cell next to the interface [Pa]
float64 temperature_k           # static temperature of that cell [K]
float64 velocity_m_s            # flow velocity of that cell, positive towards the rear of the train [m/s]
float64 mass_flux_kg            # air mass that crossed the interface towards the rear during the round [kg]
float64 pressure2_pa            # absolute static pressure of the second cell from the interface [Pa]
float64 temperature2_k          # static temperature of the second cell from the interface [K]
float64 velocity2_m_s           # flow velocity of the second cell, positive towards the rear [m/s]
