# expect: the loop through joints O1, A, B, O2 does not close with its members' lengths (ground O1-O2 0.3 m, crank O1-A 0.1 m, coupler1 A-B 0.04 m, rocker B-O2 0.25 m)
# The Watt six-bar with its first coupler shortened to 0.04 m: the first loop cannot close.
schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7850}
  section: {circle: {diameter: 0.008}}
  points:
    O1: [0.0, 0.0]
    O2: [0.3, 0.0]
    O3: [0.55, 0.25]
    A:  [0.1, 0.0]
    B:  [0.35, 0.244948974278]
    C:  [0.497822200612, 0.029434281801]
    D:  [0.775703396907, 0.142491969488]
  links:
    crank:    {points: [O1, A], length: 0.1, mass_points: 5}
    coupler1: {points: [A, B], length: 0.04, mass_points: 11}
    rocker:   {points: [O2, B, C], mass: 0.15, inertia: 2.0e-4}
    coupler2: {points: [C, D], length: 0.3, mass_points: 11}
    output:   {points: [O3, D], length: 0.25, mass_points: 9}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler1]}
    B:  {type: revolute, links: [coupler1, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
    C:  {type: revolute, links: [rocker, coupler2]}
    D:  {type: revolute, links: [coupler2, output]}
    O3: {type: revolute, links: [ground, output]}
  driven_joint: O1
  drive: {law: spin_up, theta0_deg: 0, speed: 20, ramp_time: 0.5}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 1.0, steps: 5000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 5}
