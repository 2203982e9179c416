# In-line slider-crank with a rigid crank and a flexible connecting rod, the flexible-rod
# slider-crank benchmark in the form used by Ellenbroek: crank 0.15 m turning at a constant
# 150 rad/s, rod 0.3 m, solid circular steel section
# d = 6 mm, E = 2.0e11 Pa, rho = 7870 kg/m^3; slider mass = half the rod mass; the rod starts
# undeformed (v = v' = 0 at t = 0). Rod mass = rho * pi d^2/4 * L = 0.0667557 kg.
# First pinned-pinned bending frequency of the rod: (pi/L)^2 sqrt(EI/(rho A)) = 829.2 rad/s.
# Three crank turns (2 pi / 150 s each), 720 steps per turn. docs/mechanisms.md shows the rod's
# mid-span deflection (point 11 of 21) and its convergence in N and dt.
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:   {length: 0.3, mass_points: 21}
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
