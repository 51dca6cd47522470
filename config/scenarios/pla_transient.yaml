name: pla_transient
description: sea-level static, idle to max afterburner in 1 s, hold, back to idle; exercises the limiters
duration_s: 14.0
altitude_m: 0.0
mach: 0.0
pla_deg: [[0.0, 10.0], [1.0, 10.0], [2.0, 110.0], [7.0, 110.0], [8.0, 10.0]]
vector_deg: [[0.0, 0.0]]
controller: baseline
load_model: true
seed: 1
