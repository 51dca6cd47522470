# Nozzle geometry from the sensed actuator strokes, and its aerodynamic coefficients.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 a8_m2            # geometric throat area [m^2]
float64 a9_m2            # geometric exit area [m^2]
float64 h8_m             # throat height [m]
float64 h9_m             # exit height [m]
float64 conv_angle_upper_rad  # convergent flap angle, upper, from the axis [rad]
float64 conv_angle_lower_rad  # convergent flap angle, lower, from the axis [rad]
float64 div_angle_upper_rad   # divergent flap angle, upper, from the axis [rad]
float64 div_angle_lower_rad   # divergent flap angle, lower, from the axis [rad]
float64 throat_tilt_rad  # tilt of the throat line from the vertical [rad]
float64 vector_geom_deg  # geometric vector angle [deg]
float64 vector_eff_deg   # effective (thrust) vector angle, eq 18 [deg]
float64 c_a8e            # effective throat-area coefficient, eq 34 [-]
float64 c_thr            # relative thrust coefficient, eq 36 [-]
uint16 LIMIT_NONE = 0
uint16 LIMIT_STROKE = 1
uint16 LIMIT_RATE = 2
uint16 LIMIT_UNREACHABLE = 4
uint16 limit_flags       # OR of LIMIT_*: command clipped by stroke/rate or unreachable
