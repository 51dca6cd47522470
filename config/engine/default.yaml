# tvsim default engine: a fighter-class twin-spool mixed-flow afterburning low-bypass
# turbofan in the paper's topology (fan + HPC, no booster: 6 unknowns).
name: tvsim-default-fighter
description: >
  F100-PW-229 / F110-GE-129 class engine sized at sea-level static ISA, dry design point.
sources:
  class figures: >
    public data of the F100-PW-229 and F110-GE-129 class (airflow 100-122 kg/s, bypass ratio
    0.36-0.76, overall pressure ratio about 30, turbine entry near 1700-1750 K, dry thrust
    about 75-79 kN, afterburning 125-130 kN); numbers here chosen within those ranges
  component efficiencies: typical polytropic levels of a 3-stage fan and a 9-10 stage HPC (Walsh & Fletcher, Gas Turbine Performance, ch. 5)
  losses and bleeds: Walsh & Fletcher ch. 5 typical duct and burner losses; cooling flows of a 1700 K class HPT
  maps: pyCycle AXI5 (fan), HPCMap, HPTMap, LPTMap (config/maps/README.md, Apache-2.0)
  inertias: >
    estimates from rotor masses and radii of gyration of a 100 kg/s class engine (the paper
    takes them from GasTurb): LP spool (3-stage titanium fan + 2-stage LPT, about 200 kg at
    0.28 m) J_L 16 kg m^2; HP spool (HPC + 1-stage HPT, about 170 kg at 0.18 m) J_H 5.5 kg m^2
design:
  altitude_m: 0.0
  mach: 0.0
  airflow_kg_s: 100.0
  mixer_pt_ratio: 1.03
  t4_k: 1750.0
  t7_k: null
  nl_rpm: 10000.0
  nh_rpm: 14000.0
  mixer_core_mach: 0.40
inlet_ram_recovery: 0.995
fan: {map: AXI5, pr: 4.2, eff: 0.86}
hpc: {map: HPCMap, pr: 7.2, eff: 0.86}
hpt: {map: HPTMap, eff: 0.89, mech_eff: 0.99}
lpt: {map: LPTMap, eff: 0.90, mech_eff: 0.99}
bleeds: {lpt_frac_w25: 0.03, hpt_frac_w3: 0.06, frac_p: 0.5, frac_w: 0.5}
losses:
  inlet_duct: 0.010
  core_duct: 0.010
  booster_duct: 0.0
  burner: 0.050
  hpt_duct: 0.005
  lpt_duct: 0.010
  bypass_duct: 0.020
  mixer_duct: 0.010
  afterburner_lit: 0.060
  afterburner_unlit: 0.030
burner_eff: 0.995
fuel:  # kerosene (Jet A-1 class): its lower heating value at 298.15 K
  lhv_j_kg: 43.124e6
  source: "kerosene, Walsh & Fletcher, Gas Turbine Performance, 2nd ed. (Blackwell, 2004), ch. 3"
afterburner_eff: 0.92
nozzle: {cfg: 0.985, cd8: 1.0, design_expansion: full}
w_ext_w: 0.0
j_l_kg_m2: 16.0
j_h_kg_m2: 5.5
dt_s: 0.01
integrator: euler
# per-step solve of the map coefficients: largest relative flow/pressure mismatch accepted
# (1e-5: cruise_vector_20 figures equal to 4 digits those at 1e-8, 1.6 instead of 2.6 cycle
# evaluations per step with the linear predictor)
step_tol: 1.0e-5
pla:
  pla_idle_deg: 0.0
  pla_max_dry_deg: 70.0
  pla_max_ab_deg: 110.0
  t41_idle_k: 1050.0
  t41_max_k: 1690.0
  t7_min_ab_k: 1300.0
  t7_max_ab_k: 2000.0
