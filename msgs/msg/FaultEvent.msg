# A fault or anomaly seen by a node (or injected by a rehearsal).
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

string source            # node (or injector) that raised it
string kind              # short machine-readable kind, e.g. "stale_input", "nan_input", "solver_divergence"

uint8 SEVERITY_INFO = 0
uint8 SEVERITY_WARNING = 1
uint8 SEVERITY_ERROR = 2
uint8 SEVERITY_CRITICAL = 3
uint8 severity           # one of SEVERITY_*
string detail            # human-readable text
