# expect: (found between the computed instants t = 0 s and 2.4 s)
# where: none
# exit: 1
# A slider-crank drawn as a linkage whose rod (0.2 m) is shorter than its crank (0.3 m): it locks up
# at crank angle asin(2/3) = 41.8 deg, where the rod stands perpendicular to the guide. The drive
# decelerates and turns back at 45 deg (t = 1.8 s), between the computed instants t = 1.2 s and
# 2.4 s, both at 38 deg: every computed instant assembles, the motion between them cannot.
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
