# The paper's load-spectrum conditions (section V-B) as closed-loop runs: 20 deg deflection at
# the ground and cruise points and at three PLAs, baseline controller.
name: flight_envelope
description: cruise_vector_20's deflection at ground and cruise conditions and three PLAs
scenario: cruise_vector_20
matrix:
  altitude_m: [0.0, 10000.0]
  mach: [0.0, 0.8]
  pla_deg: [70.0, 90.0]
