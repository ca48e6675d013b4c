# A sphere falling (without gravity) onto a wall of its own material at
# 0.1 m/s, no damping or friction: R = 5 um, E = 1 GPa, nu = 0.3,
# rho = 2200 kg/m3, 0.05 um above the wall at the start. Compared with
# Johnson (1985) section 11.4 by `caldem validate` (as HertzImpact.SphereOnWallMatchesTheory).
caldem: 1
name: hertz-impact-wall
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
box: {x: 400 um, y: 400 um}
particles:
  list:
    - {x: 200 um, y: 200 um, z: 5.05 um, radius: 5 um, material: grain, velocity: [0, 0, -0.1 m/s]}
walls:
  - {name: collector, z: 0, facing: up, material: grain}
contacts:
  - {between: [grain, grain], model: hertz_mindlin, restitution: 1, friction: 0}
time_step: {rayleigh_fraction: 0.05}
run: {steps: 700}
output: {every: 1}
render: {plots: false}
