# Turbofan state: speeds, station totals, flows, thrust and the solver's health.
std_msgs/Header header   # stamp: sim time (lockstep) or wall time (realtime)
uint64 seq               # publisher sequence number, +1 per message [-]

float64 nl_rpm           # low-pressure spool mechanical speed [rpm]
float64 nh_rpm           # high-pressure spool mechanical speed [rpm]
float64 nl_rel           # NL relative to design speed [-]
float64 nh_rel           # NH relative to design speed [-]
float64 wf_main_kg_s     # main-burner fuel flow [kg/s]
float64 wf_ab_kg_s       # afterburner fuel flow [kg/s]

# Station totals, numbering as in the paper (2 fan inlet ... 9 nozzle exit).
# Index order of every station array: see station_names.
string[] station_names   # station labels, e.g. "2", "13", "16", "21", "22", "25", "3", "4", "41", "45", "5", "6", "7", "8", "9" (8 and 9 are in the nozzle fields)
float64[] tt_k           # total temperature per station [K]
float64[] pt_pa          # total pressure per station [Pa]
float64[] w_kg_s         # mass flow per station [kg/s]
float64[] far            # fuel-air ratio of the stream per station [-]

float64 airflow_kg_s     # engine inlet airflow W2 [kg/s]
float64 bypass_ratio     # bypass ratio W13/W21 [-]
float64 thrust_gross_n   # gross thrust, after C_thR [N]
float64 thrust_net_n     # net thrust (gross minus ram drag) [N]
float64 thrust_axial_n   # net thrust component along the engine axis [N]
float64 thrust_normal_n  # gross thrust component normal to the axis (pitch) [N]
float64 tsfc_kg_n_s      # thrust-specific fuel consumption [kg/(N s)]
float64 sm_fan_pct       # fan surge margin at constant corrected speed [%]
float64 sm_hpc_pct       # HPC surge margin at constant corrected speed [%]
float64 t41_k            # HP turbine rotor inlet total temperature [K]
float64 npr              # nozzle pressure ratio Pt7/p_amb [-]
float64 a8_eff_m2        # effective throat area A8 * C_A8e [m^2]
float64 solver_residual  # Newton residual norm of the last solve [-]
uint32 solver_iterations # Newton iterations of the last solve [-]
bool solver_converged    # false if the last step kept the previous good state
