# Stephenson III six-bar: a crank-rocker four-bar O1 -> A -> B <- O2 whose coupler is a ternary
# rigid plate (A, B, E); the dyad E -> F <- O3 hangs from the coupler point E to the ground pivot
# O3. The crank, the rocker O2 -> B, the link E -> F and the output rocker O3 -> F are flexible
# steel rods d = 8 mm. Drawn at crank angle 0, F on the branch to the right of O3; transmission
# angles stay above 34 deg over the turn. The crank spins up smoothly to 20 rad/s in 0.5 s, then
# runs 0.5 s at speed.
schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7850}
  section: {circle: {diameter: 0.008}}
  points:
    O1: [0.0, 0.0]
    O2: [0.3, 0.0]
    O3: [0.05, 0.45]
    A:  [0.1, 0.0]
    B:  [0.35, 0.244948974278]
    E:  [0.050210266082, 0.193703336049]
    F:  [0.231456141248, 0.365894894307]
  links:
    crank:   {points: [O1, A], length: 0.1, mass_points: 5}
    coupler: {points: [A, B, E], mass: 0.2, inertia: 3.0e-4}
    rocker:  {points: [O2, B], length: 0.25, mass_points: 9}
    link:    {points: [E, F], length: 0.25, mass_points: 9}
    output:  {points: [O3, F], length: 0.2, mass_points: 7}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
    E:  {type: revolute, links: [coupler, link]}
    F:  {type: revolute, links: [link, output]}
    O3: {type: revolute, links: [ground, output]}
  driven_joint: O1
  drive: {law: spin_up, theta0_deg: 0, speed: 20, ramp_time: 0.5}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 1.0, steps: 5000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 5}
