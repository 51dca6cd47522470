# One electro-hydraulic servo actuator channel (part of ActuatorState).
uint8 A8_UPPER = 0
uint8 A8_LOWER = 1
uint8 A9_UPPER = 2
uint8 A9_LOWER = 3
uint8 channel            # one of the channel constants above

float64 position_m       # piston position (true) [m]
float64 velocity_m_s     # piston velocity [m/s]
float64 p_a_pa           # cap-side chamber pressure [Pa]
float64 p_b_pa           # rod-side chamber pressure [Pa]
float64 spool_m          # servo-valve spool position [m]
float64 sensor_m         # LVDT reading [m]
float64 load_force_n     # external load force applied to the rod [N]
float64 command_m        # position command being tracked [m]
float64 current_a        # servo-valve torque-motor current [A]

uint8 STATUS_OK = 0
uint8 STATUS_END_STOP = 1
uint8 STATUS_SATURATED = 2
uint8 STATUS_STALE_INPUT = 3
uint8 STATUS_FAULT = 4
uint8 status             # one of STATUS_*
