# A glass sphere (0.5 mm radius) dropped at 20 m/s on a glass plate at the
# default step of 0.2 Rayleigh times: 18 steps in contact, and `caldem check`
# warns naming time_step.rayleigh_fraction (issue 38).
caldem: 1
name: glass-impact
materials:
  glass: {density: 2500 kg/m3, youngs_modulus: 63 GPa, poisson_ratio: 0.23}
box: {x: 1 mm, y: 1 mm}
particles:
  list:
    - {x: 0.5 mm, y: 0.5 mm, z: 0.501 mm, radius: 0.5 mm, material: glass, velocity: [0, 0, -20 m/s]}
walls:
  - {name: plate, z: 0, facing: up, material: glass}
contacts:
  - {between: [glass, glass], model: hertz_mindlin, restitution: 1}
run: {steps: 200}
