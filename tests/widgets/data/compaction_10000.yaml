# A bed of 10000 spheres (8/10/12 um) in a 250 x 250 um periodic cell pressed by
# a plate at 5 m/s: the window screenshot and the GUI benchmark of
# docs/performance.md ("GUI"). Not a validation case.
caldem: 1
name: gui-compaction-10000
seed: 11

materials:
  grain:
    density: 2200 kg/m3
    youngs_modulus: 1 GPa
    poisson_ratio: 0.3
  steel:
    density: 7800 kg/m3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.3

box: {x: 250 um, y: 250 um}

particles:
  insert:
    count: 10000
    diameters: [8 um, 10 um, 12 um]
    number_fractions: [0.25, 0.5, 0.25]
    height: 340 um
    min_gap: 0.08 um
    material: grain

walls:
  - name: collector
    z: 0 um
    facing: up
    material: steel
  - name: plate
    z: 340 um
    facing: down
    material: steel
    motion:
      - {velocity: -5 m/s, steps: 5000}

contacts:
  - between: ["*", "*"]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.4

time_step: {rayleigh_fraction: 0.2}
run: {steps: 5000}
output: {every: 500}
neighbor: {skin: 2 um}
