# Heartbeat of every node.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

string node_name         # ROS node name
uint64 step_count        # model steps done since start [-]
uint64 overruns          # steps that missed their deadline [-]
uint64 rejected_inputs   # input messages rejected (NaN, range, stale) [-]
float64 last_step_s      # wall time of the last model step [s]
float64 max_step_s       # largest step wall time so far [s]

uint8 STATE_STARTING = 0
uint8 STATE_RUNNING = 1
uint8 STATE_DEGRADED = 2
uint8 STATE_FAULT = 3
uint8 STATE_STOPPING = 4
uint8 state              # one of STATE_*
string detail            # free text on DEGRADED/FAULT, else empty
