# Watt II six-bar: two four-bars in series. The crank O1 -> A drives the coupler A -> B and the
# ternary rocker (O2, B, C), a rigid steel plate pivoted at O2; its arm O2 -> C drives the second
# coupler C -> D and the output rocker O3 -> D. The crank, both couplers and the output rocker are
# flexible steel rods d = 8 mm. Drawn at crank angle 0; the output dyad on the branch with D to the
# right of C. Both loops are crank-rocker with transmission angles above 30 deg over the turn.
# The crank spins up smoothly to 20 rad/s in 0.5 s, then runs 0.5 s at speed.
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
    coupler1: {points: [A, B], length: 0.35, mass_points: 11}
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
