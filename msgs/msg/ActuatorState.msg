# State of the nozzle actuators: all four channels, or one on a single-actuator rig.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

ActuatorChannel[<=4] channels  # one entry per running channel, in channel order
