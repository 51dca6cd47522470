# Position commands for the four nozzle actuators (kinematics -> actuators).
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 a8_upper_m       # A8 upper actuator stroke command [m]
float64 a8_lower_m       # A8 lower actuator stroke command [m]
float64 a9_upper_m       # A9 upper actuator stroke command [m]
float64 a9_lower_m       # A9 lower actuator stroke command [m]
