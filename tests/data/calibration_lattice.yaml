# The calibration test's case (tests/app/calibrate_synthetic.cmake): a simple
# cubic lattice of 27 spheres in 9 columns, the spheres of a column 0.1 um
# apart and bonded across the gap (Hertzian bonds, gimenez2018 eqs. 4-14),
# the bottom ones on the collector and the plate on the top ones; compacted
# by 2 % and released. Up to about 0.9 % the bonds carry the load in series
# with the Hertz contacts on the walls; then the gaps close and the spheres'
# own Hertz contacts stiffen the curve. The pressure against compression so
# depends on the bond stiffness and on E in different ways, and both follow
# from it. The values here are where the test's search starts: E twice and
# the bond stiffness half those of its target (1 GPa, 1e13 N/m3).
caldem: 1
name: calibration-lattice
seed: 1
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 2 GPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m3, youngs_modulus: 210 GPa, poisson_ratio: 0.3}
box: {x: 30 um, y: 30 um}
particles:
  list:
    - {x: 5 um, y: 5 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 5 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 5 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 15 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 15 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 15 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 25 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 25 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 25 um, z: 5 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 5 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 5 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 5 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 15 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 15 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 15 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 25 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 25 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 25 um, z: 15.1 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 5 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 5 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 5 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 15 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 15 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 15 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 5 um, y: 25 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 15 um, y: 25 um, z: 25.2 um, radius: 5 um, material: grain}
    - {x: 25 um, y: 25 um, z: 25.2 um, radius: 5 um, material: grain}
bonds: {csv: calibration_lattice_bonds.csv}
walls:
  - {name: collector, z: 0, facing: up, material: steel}
  - {name: plate, z: 30.2 um, facing: down, material: steel}
contacts:
  - between: [grain, grain]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.3
    bond:
      model: hertzian_bond
      normal_stiffness: 5e12 N/m3
      shear_stiffness: 5e12 N/m3
      tensile_strength: 1e12 Pa
      shear_strength: 1e12 Pa
      damping: 1
  - {between: [grain, steel], model: hertz_mindlin, restitution: 0.5, friction: 0.3}
process:
  compaction:
    plate: plate
    speed: 0.02 m/s
    stages: [{strain: 0.02}]
# Fixed, so that the output rows do not move with E (0.2 of the Rayleigh
# time at 4 GPa, near the largest E the test's bounds allow).
time_step: 4 ns
run: {steps: 100000}
output: {every: 20}
render: {plots: false}
