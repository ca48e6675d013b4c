# Head-on impact of two equal spheres without damping or friction (the
# peers' check, ../shared/peers RESULTS.md section 5, and HertzImpact.* in
# tests/core/contact/hertz_impact_test.cpp): R = 5 um, E = 1 GPa, nu = 0.3,
# rho = 2200 kg/m3, approach speed 0.1 m/s, 0.05 um apart at the start.
# `caldem validate` compares the peak overlap and force, the contact time
# and the rebound with the closed form of Johnson (1985) section 11.4.
caldem: 1
name: hertz-impact-pair
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
box: {x: 400 um, y: 400 um}
particles:
  list:
    - {x: 200 um, y: 200 um, z: 200 um, radius: 5 um, material: grain, velocity: [0.05 m/s, 0, 0]}
    - {x: 210.05 um, y: 200 um, z: 200 um, radius: 5 um, material: grain, velocity: [-0.05 m/s, 0, 0]}
contacts:
  - {between: [grain, grain], model: hertz_mindlin, restitution: 1, friction: 0}
time_step: {rayleigh_fraction: 0.05}
run: {steps: 700}
output: {every: 1}
render: {plots: false}
