# input/slider_crank_ellenbroek.yaml with a finite-element rod: rigid crank 0.15 m at 150 rad/s,
# rod 0.3 m of d = 6 mm steel, slider half the rod mass, the rod undeformed at t = 0. The rod is
# pinned to the rigid crank (translations held at A, rotation free) and to the slider (free along
# the guide, carrying the slider's mass). Mid-span is node 4 of 8 elements (station 5 of 9).
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:   {length: 0.3, elements: 8}
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {element: hermite_fe, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
