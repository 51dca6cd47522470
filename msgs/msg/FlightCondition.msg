# Flight condition and pilot inputs, as the flight-control computer sends them.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 altitude_m       # geopotential pressure altitude [m]
float64 mach             # flight Mach number [-]
float64 pla_deg          # power-lever angle [deg]; 0-70 dry, 70 max dry, 70-110 afterburning
float64 t_amb_k          # ambient static temperature, ISA plus day offset [K]
float64 p_amb_pa         # ambient static pressure, ISA [Pa]
float64 dt_isa_k         # day temperature offset from ISA [K]
float64 vector_cmd_deg   # pitch vector-angle demand from flight control [deg]; + = jet deflected down (normal thrust up)
