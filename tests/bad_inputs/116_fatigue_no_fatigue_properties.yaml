# expect: the fatigue analysis needs endurance_limit
# command: fatigue
# args: --out {tmp}/out
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:   {length: 0.3, mass_points: 21}
  slider: {mass: 0.0334}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 1.0e-5}
time: {end: 0.12566370614359174, steps: 2160}

