# ROS parameters of the engine node, as --params-file reads them (./tvsim run passes this file, then the
# run's own -p overrides: scenario, clock, controller, recording, absent, faults). Checked at load
# against tvsim/graph/params.py (names, types, ranges); tunables also take a runtime set:
#   ros2 param set /engine safe_after_s 0.8   (refused with the reason outside its range)
engine:
  ros__parameters:
    safe_after_s: 0.0          # [s] 0: the node's entry in config/bus.yaml (0.5 s by default); else above the input deadline
    diagnostics_period_s: 1.0  # [s] 0.1-60: the /diagnostics status period
