# expect: element hermite_fe needs the section's area
schema: 1
mechanism:
  type: four_bar
  ground_length: 0.7
  branch: open
  material: {E: 200.0e9, density: 7800}
  section: {I: 2.0e-10, area: 3.0e-5, fibre_distance: 0.004}
  links:
    crank:   {length: 0.3, mass: 0.118, elements: 2}
    coupler:
      length: 0.8
      elements: 4
      segments:
        - {length: 0.3}
        - {length: 0.5, mass: 0.2, section: {I: 1.0e-10}}
    rocker:  {length: 0.6, mass: 0.235, elements: 3}
  drive: {theta0_deg: 30, omega0: 0.1, alpha: 0.85}
model: {element: hermite_fe}
time: {end: 3.0, steps: 30}
