# The crank-shaper quick-return (input/quick_return_shaper.yaml) written as a general linkage:
# rigid crank O2 -> A carrying the sliding block at A, the block sliding in the flexible rocker
# O1 -> C (a prismatic joint on a link: its bearing force is a moving point load on the rocker),
# the flexible link C -> D, the ram a block at D on the ground guide y = 0.5 m.
schema: 1
mechanism:
  type: linkage
  material: {E: 2.0e11, density: 7850}
  points:
    O1: [0.0, 0.0]
    O2: [0.0, 0.3]
    A:  [0.1, 0.3]
    C:  [0.158, 0.474]
    D:  [0.407, 0.5]
    G1: [0.0, 0.5]
    G2: [1.0, 0.5]
  links:
    crank:  {points: [O2, A], length: 0.1, rigid: true, section: {circle: {diameter: 0.02}}}
    rocker: {points: [O1, C], length: 0.5, mass_points: 15, section: {rectangle: {width: 0.01, height: 0.02}}}
    link:   {points: [C, D], length: 0.25, mass_points: 9, section: {circle: {diameter: 0.01}}}
  blocks:
    block: {at: A, mass: 0.1}
    ram:   {at: D, mass: 2.0}
  joints:
    O2:    {type: revolute, links: [ground, crank]}
    A:     {type: revolute, links: [crank, block]}
    slot:  {type: prismatic, links: [rocker, block]}
    O1:    {type: revolute, links: [ground, rocker]}
    C:     {type: revolute, links: [rocker, link]}
    D:     {type: revolute, links: [link, ram]}
    guide: {type: prismatic, links: [ground, ram], line: [G1, G2]}
  driven_joint: O2
  drive: {law: spin_up, theta0_deg: 0, speed: 20, ramp_time: 0.5}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 1.5, steps: 15000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 10}
