# The seed four-bar with finite-element links (input/vesal_fourbar_fe.yaml) written as a general
# linkage: the same links, section, drive, model and run. The links share their hinge translations
# at A and B, the ground pivots O1 and O2 are held, the crank's root is pinned at the driven joint O1.
# The points are the drawing at the start (crank at 30 deg, open branch); only the ground pivots are
# exact, the moving joints are the guess that picks the branch.
schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, area: 5.0265e-5, fibre_distance: 0.004}
  points:
    O1: [0.0, 0.0]
    O2: [0.7, 0.0]
    A:  [0.26, 0.15]
    B:  [0.96, 0.54]
  links:
    crank:   {points: [O1, A], length: 0.3, mass: 0.118, elements: 4}
    coupler: {points: [A, B], length: 0.8, mass: 0.314, elements: 8}
    rocker:  {points: [O2, B], length: 0.6, mass: 0.235, elements: 6}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
  driven_joint: O1
  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}
model: {element: hermite_fe, mass: consistent, crank_root: pinned, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 3.0, steps: 3000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions, slope, axial, axial_stress, combined, hinges], every: 1}
