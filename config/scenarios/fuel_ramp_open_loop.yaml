name: fuel_ramp_open_loop
description: the paper's Fig 16; main fuel ramped open loop at sea level static, A8 held
duration_s: 8.0
altitude_m: 0.0
mach: 0.0
pla_deg: [[0.0, 40.0]]
vector_deg: [[0.0, 0.0]]
open_loop_fuel_kg_s: [[0.0, 0.8], [1.0, 0.8], [3.0, 1.5], [8.0, 1.5]]
controller: baseline
load_model: true
seed: 1
