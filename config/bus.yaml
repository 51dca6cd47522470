# The FADEC bus: every topic, its message type, publisher, subscribers, rate and QoS.
# The one topic table: nodes, supervisor, recorder and the ICD (docs/ICD.md) read it.
# Rates are publication rates in Hz (null = event-driven). QoS durations in ms (null = infinite).
# Validated at load: ./tvsim icd fails with FILE: KEY: allowed (got VALUE) on a bad entry.
version: 1

qos_profiles:
  control:            # periodic control signals: subscribers use the latest sample; the short
    reliability: reliable   # history lets a lockstep subscriber pick the exact tick's sample
    durability: volatile
    history: keep_last
    depth: 10
    deadline_ms: 100  # >= 5 periods of the slowest control topic (50 Hz)
    liveliness: automatic
    liveliness_lease_ms: 1000
  health:             # heartbeats: a missed one is visible through the lease
    reliability: reliable
    durability: volatile
    history: keep_last
    depth: 10
    deadline_ms: 500
    liveliness: automatic
    liveliness_lease_ms: 2000
  events:             # fault events: keep them all, late joiners get the recent ones
    reliability: reliable
    durability: transient_local
    history: keep_last
    depth: 100
    liveliness: automatic
  lockstep:           # tick protocol: nothing may be lost, a burst of answers is queued
    reliability: reliable
    durability: volatile
    history: keep_last
    depth: 100
    liveliness: automatic
  clock:              # /clock as rclcpp::ClockQoS: best effort, depth 1
    reliability: best_effort
    durability: volatile
    history: keep_last
    depth: 1

nodes:
  flight_conditions:
    description: scenario source; flight condition, PLA and vector demand as the flight-control computer sends them
    step_rate_hz: 50
  controller:
    description: FADEC; NH by main fuel flow, NL by A8, limit protection, vector-angle rate limit
    step_rate_hz: 100
  nozzle_kinematics:
    description: inverse kinematics (demands to four actuator strokes) and forward kinematics (sensed strokes to A8, A9, flap angles, vector angle)
    step_rate_hz: 100
  actuators:
    description: four electro-hydraulic servo actuators (A8/A9 upper/lower), servo physics substepped inside
    step_rate_hz: 200
  load_estimator:
    description: aerodynamic flap loads and actuator forces (eq 1-23), C_A8e and C_thR
    step_rate_hz: 50
  engine:
    description: twin-spool mixed-flow afterburning turbofan, component-level transient model
    step_rate_hz: 100
  supervisor:
    description: launches and watches the nodes; drives /clock in lockstep mode
  recorder:
    description: writes every topic to a rosbag2-compatible MCAP bag

topics:
  - name: /fcc/flight_condition
    type: tvsim_msgs/msg/FlightCondition
    publisher: flight_conditions
    subscribers: [controller, load_estimator, recorder]
    rate_hz: 50
    qos: control
    description: flight condition, PLA and pitch vector-angle demand
  - name: /fadec/command
    type: tvsim_msgs/msg/FadecCommand
    publisher: controller
    subscribers: [engine, recorder]
    rate_hz: 100
    qos: control
    description: fuel-flow and nozzle demands with the active limiter
  - name: /fadec/nozzle_command
    type: tvsim_msgs/msg/NozzleCommand
    publisher: controller
    subscribers: [nozzle_kinematics, recorder]
    rate_hz: 100
    qos: control
    description: A8, A9 and vector-angle demand to the nozzle kinematics
  - name: /nozzle/actuator_command
    type: tvsim_msgs/msg/ActuatorCommand
    publisher: nozzle_kinematics
    subscribers: [actuators, recorder]
    rate_hz: 100
    qos: control
    description: four actuator stroke commands from the inverse kinematics
  - name: /nozzle/actuator_state
    type: tvsim_msgs/msg/ActuatorState
    publisher: actuators
    subscribers: [nozzle_kinematics, recorder]
    rate_hz: 200
    qos: control
    description: sensed actuator positions, pressures and loads
  - name: /nozzle/state
    type: tvsim_msgs/msg/NozzleState
    publisher: nozzle_kinematics
    subscribers: [engine, load_estimator, recorder]
    rate_hz: 100
    qos: control
    description: real A8, A9, flap angles and vector angle from the sensed strokes, C_A8e and C_thR
  - name: /nozzle/loads
    type: tvsim_msgs/msg/ActuatorLoads
    publisher: load_estimator
    subscribers: [actuators, nozzle_kinematics, engine, recorder]
    rate_hz: 50
    qos: control
    description: flap resultant forces and centres, the actuator forces they need, C_thR and the effective vector angle
  - name: /tvsim/tick
    type: tvsim_msgs/msg/LockstepTick
    publisher: supervisor
    subscribers: [flight_conditions, controller, nozzle_kinematics, actuators, load_estimator, engine, recorder]
    rate_hz: 200
    qos: lockstep
    description: lockstep mode only, the supervisor announces each tick of simulated time
  - name: /tvsim/tick_done
    type: tvsim_msgs/msg/LockstepTick
    publisher: all
    subscribers: [supervisor, recorder]
    rate_hz: null
    qos: lockstep
    description: lockstep mode only, every node answers when its step for the tick is published
  - name: /engine/state
    type: tvsim_msgs/msg/EngineState
    publisher: engine
    subscribers: [controller, load_estimator, recorder]
    rate_hz: 100
    qos: control
    description: spool speeds, station totals, thrust, margins and solver health
  - name: /tvsim/health
    type: tvsim_msgs/msg/NodeHealth
    publisher: all
    subscribers: [supervisor, recorder]
    rate_hz: 10
    qos: health
    description: heartbeat of every node
  - name: /tvsim/faults
    type: tvsim_msgs/msg/FaultEvent
    publisher: all
    subscribers: [supervisor, recorder]
    rate_hz: null
    qos: events
    description: faults and anomalies, when they happen
  - name: /clock
    type: rosgraph_msgs/msg/Clock
    publisher: supervisor
    subscribers: [flight_conditions, controller, nozzle_kinematics, actuators, load_estimator, engine, recorder]
    rate_hz: 200
    qos: clock
    description: simulation time in lockstep mode (one tick per fastest node period)
