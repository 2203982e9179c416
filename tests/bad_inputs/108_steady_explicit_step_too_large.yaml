# expect: central_difference is stable only for omega dt <= 2: the cycle's step T / 720 at omega = 150 rad/s, 5.81776e-05 s, exceeds its stable step 1.28241e-05 s
# where: file-only
# exit: 2
# command: steady
# args: -o {tmp}/out
# run refuses this explicit step (its stable step is 1.28e-5 s, info's stable_dt); the steady state
# took it without the check and the Floquet eigenvalues of the exploded map were uninitialised.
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
integrator: {type: central_difference}
