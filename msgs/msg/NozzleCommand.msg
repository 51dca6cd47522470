# Nozzle geometry demand (FADEC -> nozzle kinematics).
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 a8_m2            # throat-area demand [m^2]
float64 a9_m2            # exit-area demand [m^2]; <= 0 means use the A9/A8 schedule
float64 vector_deg       # geometric pitch vector-angle demand [deg]
