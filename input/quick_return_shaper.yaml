# Crank-shaper quick-return (docs/mechanisms.md): rigid crank 0.1 m about O2 = (0, 0.3 m), block in
# the slot of a flexible steel rocker 0.5 m long pivoted at O1 = (0, 0), a flexible link 0.25 m from
# the rocker's tip to the ram, ram on the guide y = 0.5 m. Rocker: rectangular bar 10 mm wide,
# 20 mm deep in the plane of motion (I = 6.67e-9 m^4); link: round bar d = 10 mm. Block 0.1 kg,
# ram 2 kg. The crank spins up smoothly to 20 rad/s (191 rpm) in 0.5 s, then runs 1 s at speed.
# Forward/return time ratio (pi + 2 asin(1/3)) / (pi - 2 asin(1/3)) = 1.552.
schema: 1
mechanism:
  type: quick_return
  pivot_distance: 0.3
  ram_height: 0.5
  branch: right
  material: {E: 2.0e11, density: 7850}
  links:
    crank:  {length: 0.1, rigid: true, section: {circle: {diameter: 0.02}}}
    rocker: {length: 0.5, mass_points: 15, section: {rectangle: {width: 0.01, height: 0.02}}}
    link:   {length: 0.25, mass_points: 9, section: {circle: {diameter: 0.01}}}
  block: {mass: 0.1}
  ram: {mass: 2.0}
  drive: {law: spin_up, theta0_deg: 0, speed: 20, ramp_time: 0.5}
model: {form: load, initial_acceleration: consistent}
damping: {rayleigh_mass: 0.0, rayleigh_stiffness: 0.0}
time: {end: 1.5, steps: 15000}
integrator: {type: newmark, beta: 0.25, gamma: 0.5}
solver: {type: auto}
output: {fields: [deflection, moment, stress, reactions], every: 10}
