# expect: steady: the cycle at omega = 150 rad/s does not close: its closing revolution ends
# where: none
# exit: 1
# command: steady
# args: --steps-per-rev 1 -o {tmp}/out
# One step per revolution: the "cycle" exited 0 with residual 2.0 and max |v| 3e-18 m (720 steps:
# 3.8e-3 m), verdict undamped-neutral although the scene is damped.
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
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 150}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 5.0, rayleigh_stiffness: 0.0}
time: {end: 0.12566370614359174, steps: 2160}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
