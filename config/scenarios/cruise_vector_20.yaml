# The paper's Fig 17: subsonic cruise, fast deflection to 20 deg, hold, back to centre.
name: cruise_vector_20
description: H = 10 km, Mach 0.8, PLA 70; vector demand 0 -> 20 deg at t = 1 s, hold, back at t = 5 s
duration_s: 9.0
altitude_m: 10000.0
mach: 0.8
pla_deg: [[0.0, 70.0]]
vector_deg: [[0.0, 0.0], [1.0, 0.0], [1.01, 20.0], [5.0, 20.0], [5.01, 0.0]]
controller: baseline
load_model: true
seed: 1
