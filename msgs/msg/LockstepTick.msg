# Lockstep clock protocol: the supervisor announces horizon tick k (step every due tick up to k); a node answers each tick it steps.
std_msgs/Header header   # stamp: lockstep, the tick's simulation time; realtime start, the wall time of tick 0 (the bus frame)
uint64 seq               # publisher sequence number, +1 per message [-]

uint64 tick              # tick index k (simulation time = k x base period) [-]
string node_name         # empty on the supervisor's announcement; the node's name on its answer
bool stop                # true on the supervisor's last announcement: finish and exit
