# tvsim FADEC: the paper's control plan (NH by main fuel flow, NL by A8), limit protection
# with min/max selection, afterburner, vector-angle rate limit. SI units, speeds in rpm.
name: tvsim-default-fadec
schedules:
  # corrected-speed demands vs PLA; generated from the default engine's open-loop PLA schedule
  # at SLS ISA (./tvsim steady --pla P --alt 0 --mach 0), so closed loop lands on it there;
  # physical demand = corrected x sqrt(Tt2 / 288.15 K)
  pla_deg:     [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0]
  nh_corr_rpm: [11605.0, 11945.0, 12293.0, 12637.0, 12968.0, 13300.0, 13631.0, 13960.0]
  nl_corr_rpm: [7277.0, 7792.0, 8172.0, 8472.0, 8813.0, 9176.0, 9552.0, 9950.0]
afterburner:
  pla_light_deg: 70.0
  # afterburner fuel / P3 [kg/s per MPa] vs PLA (open-loop schedule of the same engine)
  pla_deg:      [70.0, 80.0, 90.0, 100.0, 110.0]
  wf_over_p3:   [0.0, 0.66, 0.88, 1.11, 1.36]
  rate_kg_s2: 1.5
a8_schedule:
  # open-loop A8 vs the afterburner fuel actually delivered (Wf_ab/P3, kg/s per MPa): design
  # A8 dry, opening with the afterburner as the same engine's schedule does to hold NL; the NL
  # loop trims around it within +-trim_max
  wf_ab_over_p3: [0.0, 0.66, 0.88, 1.11, 1.36]
  a8_m2:         [0.1914, 0.2622, 0.2799, 0.2970, 0.3138]
  trim_max: 0.15
limits:
  t41_max_k: 1720.0
  nh_max_rpm: 14250.0
  nl_max_rpm: 10250.0
  sm_hpc_min_pct: 12.0
  wf_min_kg_s: 0.12
  wf_max_kg_s: 2.2
  wf_rate_up_kg_s2: 1.2
  wf_rate_down_kg_s2: 2.0
  wf_over_p3_min: 0.25          # deceleration schedule floor [kg/s per MPa] (flame-out protection)
  a8_range_m2: [0.17, 0.36]
  a8_rate_m2_s: 0.25
  vector_rate_deg_s: 60.0
  vector_range_deg: 20.0
gains:
  # velocity-form PI loops: d(output)/dt = kp de/dt + ki e; one shared integrator per output
  nh:      {kp: 1.0e-3, ki: 2.5e-3}     # kg/s per rpm
  nh_max:  {kp: 1.0e-3, ki: 5.0e-3}
  nl_max:  {kp: 1.0e-3, ki: 5.0e-3}
  t41_max: {kp: 2.0e-3, ki: 1.0e-2}     # kg/s per K
  sm_min:  {kp: 0.0, ki: 2.0e-1}        # kg/s per % margin (integral only: the margin estimate is noisy)
  nl_a8:   {kp: 3.0e-4, ki: 8.0e-4}     # A8 trim (fraction of the scheduled A8) per rpm
compensation:
  # compensated mode: the fed-forward C_A8e reaches the A8 command through a first-order lag
  # (5 control periods) that spreads its steps so the A8 stroke commands move no faster than
  # the deflection makes them (cruise_vector_20: upper A8 max |x - x_cmd| 0.50 % of stroke
  # unshaped, 0.26 % shaped; NL variation 0.094 % -> 0.10 %; docs/CONTROL.md)
  c_a8e_lag_s: 0.05
