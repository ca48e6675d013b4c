# The head-on pair of hertz_impact_pair.yaml with a restitution of 0.5: the
# damping prefactor is solved from the dimensionless Hertz impact for the
# set e (core/contact/restitution.h), so the spheres part at half their
# approach speed (Restitution.* in tests/core/contact/hertz_impact_test.cpp).
caldem: 1
name: restitution-pair
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
box: {x: 400 um, y: 400 um}
particles:
  list:
    - {x: 200 um, y: 200 um, z: 200 um, radius: 5 um, material: grain, velocity: [0.05 m/s, 0, 0]}
    - {x: 210.05 um, y: 200 um, z: 200 um, radius: 5 um, material: grain, velocity: [-0.05 m/s, 0, 0]}
contacts:
  - {between: [grain, grain], model: hertz_mindlin, restitution: 0.5, friction: 0}
time_step: {rayleigh_fraction: 0.05}
run: {steps: 700}
output: {every: 1}
render: {plots: false}
