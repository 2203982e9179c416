# expect: the guide line from 'G1' to 'G2' has zero length
# where: file
schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  points:
    O:  [0.0, 0.0]
    A:  [0.15, 0.0]
    B:  [0.45, 0.0]
    G1: [0.0, 0.0]
    G2: [0.0, 0.0]
  links:
    crank: {points: [O, A], length: 0.15, rigid: true}
    rod:   {points: [A, B], length: 0.3, mass_points: 21}
  blocks:
    slider: {at: B, mass: 0.033377851148064755}
  joints:
    O:     {type: revolute, links: [ground, crank]}
    A:     {type: revolute, links: [crank, rod]}
    B:     {type: revolute, links: [rod, slider]}
    guide: {type: prismatic, links: [ground, slider], line: [G1, G2]}
  driven_joint: O
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 1}
