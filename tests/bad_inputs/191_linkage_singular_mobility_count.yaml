# expect: the linkage is singular as drawn (crank angle 0 deg, t = 0 s): its constraint equations are dependent
# command: run
# args: -o {tmp}/out
# A four-bar, a strut pinned to the ground at both ends (over-constrained) and a block pinned to the
# ground without a guide (free to turn): Gruebler counts mobility 1, the Jacobian is singular.
schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  points:
    O1: [0.0, 0.0]
    O2: [0.7, 0.0]
    A:  [0.3, 0.0]
    B:  [0.7, 0.6]
    C:  [1.0, 0.0]
    D:  [1.0, 0.5]
    P:  [2.0, 0.0]
  links:
    crank:   {points: [O1, A], length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {points: [A, B], length: 0.7211102550927979, mass: 0.314, mass_points: 13}
    rocker:  {points: [O2, B], length: 0.6, mass: 0.235, mass_points: 10}
    strut:   {points: [C, D], length: 0.5, mass: 0.2, mass_points: 5}
  blocks:
    wheel: {at: P, mass: 0.1}
  joints:
    O1: {type: revolute, links: [ground, crank]}
    A:  {type: revolute, links: [crank, coupler]}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
    C:  {type: revolute, links: [ground, strut]}
    D:  {type: revolute, links: [ground, strut]}
    P:  {type: revolute, links: [ground, wheel]}
  driven_joint: O1
  drive: {theta0_deg: 0, omega0: 1, alpha: 0}
time: {end: 1.0, steps: 50}
