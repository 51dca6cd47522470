# Aerodynamic flap loads (eq 21-23) and the actuator forces they need (eq 1-16).
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

# Flight condition the loads were computed for.
float64 altitude_m       # [m]
float64 mach             # [-]
float64 pla_deg          # [deg]
float64 vector_deg       # geometric vector angle used [deg]
float64 npr              # nozzle pressure ratio used [-]

float64 conv_force_upper_n   # convergent flap resultant P_E, upper, eq 23 [N]
float64 conv_force_lower_n   # convergent flap resultant P_E, lower, eq 23 [N]
float64 conv_centre_upper_m  # its centre X_E from hinge, upper [m]
float64 conv_centre_lower_m  # its centre X_E from hinge, lower [m]
float64 div_force_upper_n    # divergent flap resultant F, upper, eq 21 [N]
float64 div_force_lower_n    # divergent flap resultant F, lower, eq 21 [N]
float64 div_centre_upper_m   # its centre X_C from hinge, eq 22, upper [m]
float64 div_centre_lower_m   # its centre X_C from hinge, eq 22, lower [m]

float64 f_a8_upper_n     # A8 upper actuator force, eq 8 [N]
float64 f_a8_lower_n     # A8 lower actuator force, eq 8 [N]
float64 f_a9_upper_n     # A9 upper actuator force, eq 4 [N]
float64 f_a9_lower_n     # A9 lower actuator force, eq 4 [N]

float64 c_thr            # relative thrust coefficient at this pose, eq 36 [-]
float64 vector_eff_rad   # effective vector angle from the exit-plane thrust, eq 18 [rad]
