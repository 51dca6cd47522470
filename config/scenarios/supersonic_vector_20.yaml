name: supersonic_vector_20
description: H = 10 km, Mach 1.2, PLA 110 (max afterburner); the same manoeuvre as cruise_vector_20
duration_s: 9.0
altitude_m: 10000.0
mach: 1.2
pla_deg: [[0.0, 110.0]]
vector_deg: [[0.0, 0.0], [1.0, 0.0], [1.01, 20.0], [5.0, 20.0], [5.01, 0.0]]
controller: baseline
load_model: true
seed: 1
