# expect: a link needs a name that is not empty or blank
# exit: 2
# An empty name gave columns ".1", ".2", ...; a blank one columns that readers trim.
schema: 1
mechanism:
  type: linkage
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, fibre_distance: 0.004}
  points:
    O1: [0.0, 0.0]
    O2: [0.7, 0.0]
    A:  [0.26, 0.15]
    B:  [0.96, 0.54]
  links:
    "": {points: [O1, A], length: 0.3, mass: 0.118, mass_points: 5}
    coupler: {points: [A, B], length: 0.8, mass: 0.314, mass_points: 13}
    rocker:  {points: [O2, B], length: 0.6, mass: 0.235, mass_points: 10}
  joints:
    O1: {type: revolute, links: [ground, ""]}
    A:  {type: revolute, links: ["", coupler], at: A}
    B:  {type: revolute, links: [coupler, rocker]}
    O2: {type: revolute, links: [ground, rocker]}
  driven_joint: O1
  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}
time: {end: 3.0, steps: 30}
