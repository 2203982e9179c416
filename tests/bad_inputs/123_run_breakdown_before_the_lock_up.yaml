# expect: the linkage passes a toggle position (the loop through joints O, A, B, guide is singular) and would change its assembly branch at crank angle 41.8
# where: none
# exit: 1
# command: run
# args: --set time.steps=20000 -o {tmp}/out
# 103 at 20000 steps: the crank's deflection 5.33 m exceeded its length before the lock-up.
schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  points:
    O:  [0.0, 0.0]
    A:  [0.285316954888546, -0.09270509831248422]
    B:  [0.4625336717830666, 0.0]
    G1: [0.0, 0.0]
    G2: [1.0, 0.0]
  links:
    crank: {points: [O, A], length: 0.3, mass: 0.1, mass_points: 5}
    rod:   {points: [A, B], length: 0.2, mass: 0.08, mass_points: 7}
  blocks:
    slider: {at: B, mass: 0.05}
  joints:
    O:     {type: revolute, links: [ground, crank]}
    A:     {type: revolute, links: [crank, rod]}
    B:     {type: revolute, links: [rod, slider]}
    guide: {type: prismatic, links: [ground, slider], line: [G1, G2]}
  driven_joint: O
  drive: {law: constant_acceleration, theta0_deg: -18, omega0: 1.2217304763960306, alpha: -0.6787391535533503}
time: {end: 3.6, steps: 3}
