# FADEC outputs: fuel and nozzle demands, with which limiter is in control.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 wf_main_cmd_kg_s # main fuel-flow command [kg/s]
float64 wf_ab_cmd_kg_s   # afterburner fuel-flow command [kg/s]
float64 a8_cmd_m2        # throat-area command [m^2]
float64 a9_cmd_m2        # exit-area command [m^2]
float64 vector_cmd_deg   # rate-limited pitch vector-angle command [deg]
float64 nh_demand_rpm    # NH demand from the PLA schedule [rpm]
float64 nl_demand_rpm    # NL demand from the PLA schedule [rpm]

uint8 MODE_STARTUP = 0
uint8 MODE_DRY = 1
uint8 MODE_AFTERBURNER = 2
uint8 MODE_FAULT = 3
uint8 mode               # one of MODE_*

uint8 CONTROLLER_BASELINE = 0
uint8 CONTROLLER_COMPENSATED = 1
uint8 controller         # one of CONTROLLER_*: paper PID or deflection-compensated

# Limiter flags: bit set = that limit is active (min/max selection winner below).
uint16 LIMIT_NONE = 0
uint16 LIMIT_T41_MAX = 1
uint16 LIMIT_NH_MAX = 2
uint16 LIMIT_NL_MAX = 4
uint16 LIMIT_SM_HPC_MIN = 8
uint16 LIMIT_ACCEL = 16
uint16 LIMIT_DECEL = 32
uint16 LIMIT_WF_RATE = 64
uint16 LIMIT_A8_RANGE = 128
uint16 LIMIT_A8_RATE = 256
uint16 LIMIT_VECTOR_RATE = 512
uint16 limiter_flags     # OR of LIMIT_* [-]
string fuel_loop_in_control  # name of the loop that won the min/max selection, e.g. "nh", "t41"
