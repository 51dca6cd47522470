# The paper's control comparison (section VI, Fig 17): baseline PID against the
# deflection-compensated FADEC, at the cruise point, for four peak vector angles.
name: control_comparison
description: cruise_vector_20 with peak deflections 5-20 deg, baseline and compensated controller
scenario: cruise_vector_20
matrix:
  controller: [baseline, compensated]
  vector_peak_deg: [5.0, 10.0, 15.0, 20.0]
