name: actuator_step_50kn
description: the paper's Fig 15 through the full loop; A8 upper stroke stepped -50/0/+50/-50 mm under 50 kN
duration_s: 2.4
altitude_m: 0.0
mach: 0.0
pla_deg: [[0.0, 70.0]]
vector_deg: [[0.0, 0.0]]
actuator_test:
  channel: a8_upper
  stroke_m: [[0.0, -0.05], [0.6, 0.0], [1.2, 0.05], [1.8, -0.05]]
  load_n: 50000.0
controller: baseline
load_model: true
seed: 1
