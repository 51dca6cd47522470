# Lockstep clock protocol: the supervisor announces tick k; every node answers when done.
std_msgs/Header header   # stamp: the tick's simulation time
uint64 seq               # publisher sequence number, +1 per message [-]

uint64 tick              # tick index k (simulation time = k x base period) [-]
string node_name         # empty on the supervisor's announcement; the node's name on its answer
bool stop                # true on the supervisor's last announcement: finish and exit
