# Interface rehearsal (./tvsim rehearse NODE; docs/REHEARSAL.md): the limits of its checks and one
# scripted stimulus per node. The tool plays the rest of the bus to the node under test, from the
# scenario's trimmed start (the in-process runner's outputs at t < 0), and judges the node's outputs
# against the ICD (config/bus.yaml). Field paths are those of the .msg files: `a8_upper_m`,
# `pt_pa[13]` (one array element), `channels[0].position_m` (a field of one nested message).
version: 1
scenario: cruise_vector_20
limits:
  rate_tolerance_pct: 2.0       # each periodic output's mean rate within this of config/bus.yaml
  jitter_p99_ms: 15.0           # p99 of |period - nominal period| of the output header stamps [ms]
  discovery_timeout_s: 45.0     # for the node to appear with every output topic [s]
  settle_s: 1.5                 # nominal inputs before anything is measured [s]
  report_within_ms: 300.0       # a stale input reported within its QoS deadline plus this [ms]
  gap_max_periods: 5            # longest silence of an output while its inputs are stale or invalid [periods]
  gap_floor_ms: 150.0           # ... or this, if longer: a bare rclpy publisher on this VM wakes up to 111 ms
                                # late (../shared/notes/MACHINE_TIMING.md); a node that stops is silent >= 500 ms
phases_s:                       # after the settle; the rest of --duration goes to nominal (40 %) and stimulus (60 %)
  stale: 1.5                    # the stimulus input is not published (beyond the node's safe_after_s)
  recover: 1.0                  # nominal again
  invalid: 1.0                  # the stimulus field NaN for the first half, out of range for the second
step_every_s: 0.5               # stimulus: a step away from the trimmed value and back, alternately [s]
stimuli:
  controller:                   # PLA step down: the NH demand follows at once
    input: /fcc/flight_condition
    field: pla_deg
    step: -5.0                  # [deg]
    output: /fadec/command
    response: nh_demand_rpm
    gain_sign: 1
    threshold: 20.0             # [rpm]
    latency_max_ms: 60.0
    out_of_range: 500.0         # [deg]
  nozzle_kinematics:            # vector-angle demand step: the A8 upper stroke command moves (inverse kinematics)
    input: /fadec/nozzle_command
    field: vector_deg
    step: 5.0                   # [deg]
    output: /nozzle/actuator_command
    response: a8_upper_m
    gain_sign: -1
    threshold: 0.0005           # [m]
    latency_max_ms: 60.0
    out_of_range: 1.0e9         # [deg]
  actuators:                    # A8 upper stroke command step: the piston follows
    input: /nozzle/actuator_command
    field: a8_upper_m
    step: 0.002                 # [m]
    output: /nozzle/actuator_state
    response: channels[0].position_m
    gain_sign: 1
    threshold: 0.0002           # [m]
    latency_max_ms: 60.0
    out_of_range: 1.0           # [m]
  load_estimator:               # nozzle inlet total pressure +5 %: the A8 upper actuator force grows (more negative)
    input: /engine/state
    field: pt_pa[13]            # station 7
    step: 2000.0                # [Pa]
    output: /nozzle/loads
    response: f_a8_upper_n
    gain_sign: -1
    threshold: 50.0             # [N]
    latency_max_ms: 100.0
    out_of_range: 0.0           # [Pa]
  engine:                       # main fuel-flow step: NH accelerates
    input: /fadec/command
    field: wf_main_cmd_kg_s
    step: 0.05                  # [kg/s]
    output: /engine/state
    response: nh_rpm
    gain_sign: 1
    threshold: 1.0              # [rpm]
    latency_max_ms: 80.0
    out_of_range: 1000.0        # [kg/s]
