# A steel slider-crank for `flexlink fatigue` (docs/fatigue.md): a rigid crank of 0.1 m driving a
# flexible rod of 0.4 m, 20 mm wide and 5 mm deep in the mechanism's plane, and a 1 kg slider, at
# 600 rpm. The rod's fatigue properties are Shigley's stress-life estimate for cold-drawn
# AISI 1020 (R. G. Budynas, J. K. Nisbett, Shigley's Mechanical Engineering Design, 8th-10th ed.):
#   S_ut = 470 MPa, S_y = 390 MPa            Table A-20, 1020 CD;
#   S_e' = 0.5 S_ut = 235 MPa                eq. 6-8 (S_ut <= 1400 MPa);
#   k_a = 4.51 S_ut^-0.265 = 0.883           eq. 6-19, Table 6-2 (machined or cold-drawn, S_ut in MPa);
#   k_b = 1                                  bending of a non-rotating 5 mm section: the equivalent
#                                            diameter (eq. 6-24/6-25) lies below eq. 6-20's range,
#                                            where Shigley takes k_b = 1;
#   k_c = 1 (bending), k_d = 1 (room temperature), k_e = 0.897 (90 % reliability, Table 6-5);
#   S_e = 0.883 * 0.897 * 235 MPa = 186.2 MPa;
#   S-N line from f S_ut = 0.9 * 470 = 423 MPa at 10^3 cycles to S_e at 10^6 cycles (eq. 6-13,
#   f = 0.9 for S_ut below 490 MPa, Fig. 6-18), log-log: the sn_table below.
# Check the values against the edition you use; no material data are built into flexlink.
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material:
    E: 2.0e11
    density: 7850
    ultimate_strength: 470.0e6
    yield_strength: 390.0e6
    marin: {raw_endurance_limit: 235.0e6, surface: 0.883, reliability: 0.897}
    sn_table: [[1.0e3, 423.0e6], [1.0e6, 186.2e6]]
  section: {rectangle: {width: 0.020, height: 0.005}}
  links:
    crank: {length: 0.1, rigid: true}
    rod:   {length: 0.4, mass_points: 20}
  slider: {mass: 1.0}
  drive: {law: constant_speed, theta0_deg: 0, omega: 62.83185307179586}  # 600 rpm
fatigue: {mean_stress: goodman}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 2.0e-5}
time: {end: 0.1, steps: 720}  # one revolution at 600 rpm
output: {fields: [deflection, moment, stress, axial_stress], every: 1}
