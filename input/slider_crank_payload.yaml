# The Ellenbroek slider-crank (input/slider_crank_ellenbroek.yaml) with a stepped connecting rod
# that carries a payload: the rod's first 0.1 m is 8 mm in diameter, the rest 6 mm, and a 5 g
# sensor with 5e-7 kg m^2 of rotary inertia sits at 0.2 m from the crank pin. Rigid crank turning
# at a constant 100 rad/s, slider mass as in Ellenbroek's. docs/model.md, "Payloads and stepped
# links"; docs/yaml.md, `payloads` and `segments`.
schema: 1
mechanism:
  type: slider_crank
  offset: 0.0
  branch: right
  material: {E: 2.0e11, density: 7870}
  section: {circle: {diameter: 0.006}}
  links:
    crank: {length: 0.15, rigid: true}
    rod:
      length: 0.3
      mass_points: 21
      payloads: [{at: 0.2, mass: 0.005, inertia: 5.0e-7}]
      segments:
        - {length: 0.1, section: {circle: {diameter: 0.008}}}
        - {length: 0.2}
  slider: {mass: 0.033377851148064755}
  drive: {law: constant_speed, theta0_deg: 0, omega: 100}
model: {form: load, initial_acceleration: consistent}
time: {end: 0.06283185307179587, steps: 360}  # one revolution at 100 rad/s
output: {fields: [deflection, moment, stress, reactions], every: 1}
