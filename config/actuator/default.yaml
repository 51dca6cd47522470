# tvsim nozzle actuators: four electro-hydraulic servo actuators (A8 upper/lower, A9
# upper/lower), two sizes. SI units. Sources and reasoning per block.
name: tvsim-default-eha
fluid:
  # MIL-PRF-83282 hydraulic fluid near 40 C: density 850 kg/m^3; effective bulk modulus
  # 1.2 GPa (fluid ~1.6 GPa at 20 MPa, lowered for hose compliance and entrained air)
  density_kg_m3: 850.0
  bulk_modulus_pa: 1.2e9
  vapour_pressure_pa: 2.0e3        # cavitation floor of the chamber pressures (absolute)
  laminar_transition_pa: 2.0e5     # below this orifice drop the flow is taken laminar (linear)
supply:
  # 4000 psi (27.6 MPa) systems of current fighters (F-22, F-35); 3000 psi (20.7 MPa) older
  pressure_pa: 27.6e6
  return_pa: 0.35e6
relief:
  # a port relief valve on each chamber, to return: cracks at 4500 psi (113 % of supply, inside the
  # 110-125 % usual for aircraft system relief settings) and passes its rated flow at 5000 psi;
  # rated at twice the servo valve's flow, so a piston driven back at the valve's own speed is
  # relieved. The load the actuator takes is bounded by the full-flow pressure on each chamber
  # (A8: 328 kN compression, 260 kN tension; A9: 108 / 80 kN).
  cracking_pa: 31.0e6
  full_flow_pa: 34.5e6
  rated_flow_m3_s: 3.0e-3
integration:
  # fixed substep of the RK3 kernel, also the servo controller's sample period (10 kHz, as
  # digital servo amplifiers run); ./tvsim actuator bode and docs/ACTUATORS.md show the
  # eigenvalues: the stiffest real pole (the orifice pressure-flow pole at the laminar
  # transition, 14400 rad/s) times the step is 1.44, inside RK3's limit of 2.51 by 1.7x, the
  # hydraulic resonance 0.47 against sqrt(3); against a 10 us reference the closed-loop
  # response is within 0.12 dB and 1.4 deg up to 100 Hz
  substep_s: 1.0e-4
sensor:
  bandwidth_hz: 500.0              # LVDT + demodulator, first order
  noise_std_m: 0.0                 # optional white noise on the reading (seeded)
  seed: 1
types:
  a8:
    # stall force must exceed the largest A8 load of the spectrum (174 kN, docs/nozzle-spectrum)
    # with margin: cap side 27.6 MPa x 9.50e-3 m^2 = 262 kN (1.5x)
    cap_bore_m: 0.110
    rod_diameter_m: 0.050
    end_stops_m: [-0.075, 0.075]   # the actuator's own stops (bench); on the nozzle the linkage's stroke_limits_m are tighter
    dead_volume_m3: 1.5e-4         # per chamber: ports, manifold, hose
    moving_mass_kg: 35.0           # piston, rod and linkage mass reflected to the rod
    viscous_n_s_m: 8000.0
    coulomb_n: 600.0
    internal_leakage_m3_s_pa: 2.0e-13
    valve:
      rated_flow_m3_s: 1.5e-3      # 90 L/min at 7 MPa valve drop (two-stage servo valve)
      rated_drop_pa: 7.0e6
      rated_current_a: 0.010
      natural_frequency_hz: 160.0
      damping: 0.7
      underlap: 0.003              # fraction of full opening (null leakage)
    controller:
      kp_a_m: 3.0                  # A per m of position error
      ki_a_m_s: 30.0
      kd_a_s_m: 0.0
      derivative_filter_hz: 100.0
      integrate_below_m: 0.002     # conditional integration (anti-windup)
  a9:
    # largest A9 load of the spectrum 35 kN; 27.6 MPa x 3.12e-3 m^2 = 86 kN (2.5x)
    cap_bore_m: 0.063
    rod_diameter_m: 0.032
    end_stops_m: [-0.200, 0.200]   # on the nozzle: its stroke_limits_m, tighter
    dead_volume_m3: 1.0e-4
    moving_mass_kg: 20.0
    viscous_n_s_m: 4000.0
    coulomb_n: 300.0
    internal_leakage_m3_s_pa: 1.0e-13
    valve:
      rated_flow_m3_s: 1.0e-3
      rated_drop_pa: 7.0e6
      rated_current_a: 0.010
      natural_frequency_hz: 160.0
      damping: 0.7
      underlap: 0.003
    controller:
      kp_a_m: 1.5
      ki_a_m_s: 15.0
      kd_a_s_m: 0.0
      derivative_filter_hz: 100.0
      integrate_below_m: 0.002
