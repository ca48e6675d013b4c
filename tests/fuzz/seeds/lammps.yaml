# Fuzz seed: the bed of a LAMMPS data file (atom_style sphere), heat conduction on.
caldem: 1
name: fuzz-lammps
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3, heat_capacity: 700 J/(kg K), conductivity: 1 W/(m K)}
  steel: {density: 7800 kg/m3, youngs_modulus: 210 GPa, poisson_ratio: 0.3, heat_capacity: 500 J/(kg K), conductivity: 40 W/(m K)}
particles:
  lammps_data: bed.data
  materials: {1: grain}
walls:
  - {name: collector, z: 0, facing: up, material: steel, temperature: 350 K}
contacts:
  - between: ["*", "*"]
    model: eepa
    restitution: 0.5
    friction: 0.3
    surface_energy: 0.1 J/m2
thermal:
  initial_temperature: 300 K
  fixed:
    - {temperature: 280 K, z_min: 12 um}
time_step: 2 ns
run: {time: 60 ns}
output: {every: 10}
