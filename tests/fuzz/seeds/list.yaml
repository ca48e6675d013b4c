# Fuzz seed: particles listed in the file, a punch pressing them.
caldem: 1
name: fuzz-list
materials:
  grain: {density: 2.2 g/cm3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
  steel: {density: 7.8 g/cm3, youngs_modulus: 210 GPa, poisson_ratio: 0.3}
box: {x: 30 um, y: 30 um}
particles:
  list:
    - {x: 5 um, y: 5 um, z: 5 um, diameter: 10 um, material: grain}
    - {position: [15 um, 5 um, 5 um], radius: 5 um, material: grain, velocity: [0, 0, -1 m/s]}
    - {position: [25 um, 5 um, 5 um], radius: 5 um, material: grain, angular_velocity: [0, 0, 10 rad/s]}
    - {x: 10 um, y: 15 um, z: 14 um, diameter: 10 um, material: grain}
walls:
  - {name: collector, z: 0, facing: up, material: steel}
contacts:
  - between: [grain, grain]
    model: hertz_mindlin
  - between: [grain, steel]
    model: hertz_mindlin
    friction: 0.5
process:
  indentation:
    diameter: 10 um
    depth_fraction: 0.1
    speed: 1 m/s
    material: steel
time_step: {rayleigh_fraction: 0.1}
run: {steps: 40}
output: {every: 20, progress: false}
