# Fuzz seed: a bonded 4 x 4 x 2 bed read from CSV files, pressed by a plate.
caldem: 1
name: fuzz-bonded
seed: 3
materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3, heat_capacity: 700 J/(kg K), conductivity: 1 W/(m K)}
  steel: {density: 7800 kg/m3, youngs_modulus: 210 GPa, poisson_ratio: 0.3}
box: {x: 40 um, y: 40 um}
particles:
  csv: bed.csv
  length_unit: 1 um
bonds:
  csv: bed_bonds.csv
walls:
  - {name: collector, z: 0 um, facing: up, material: steel}
  - name: plate
    z: 30 um
    facing: down
    material: steel
    motion:
      - {velocity: -1 m/s, steps: 20}
      - {hold: true, time: 1 us}
contacts:
  - between: [grain, grain]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.3
    bond:
      model: parallel_bond
      normal_stiffness: 1e13 N/m3
      shear_stiffness: 1e13 N/m3
      tensile_strength: 100 MPa
      shear_strength: 100 MPa
      damping: 1
  - between: ["*", "*"]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.3
time_step: {rayleigh_fraction: 0.2}
run: {steps: 30}
output: {every: 10, state_every: 15}
neighbor: {skin: 1 um}
checks: {max_overlap_fraction: 0.5}
