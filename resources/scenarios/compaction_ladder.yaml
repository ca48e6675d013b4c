# Uniaxial compaction to a ladder of pressures (like ge2022's 300, 600 and
# 2000 bar, scaled to this soft model material), each held briefly, then
# released; writes compaction.csv, the springback and a Kawakita fit.
# Runs in 3-6 s on 2 cores (69 274 steps, 6.3 s of CPU time with 2 threads).
caldem: 1
name: compaction-ladder
seed: 7

materials:
  am:
    density: 4.75 g/cm3
    youngs_modulus: 1 GPa
    poisson_ratio: 0.3
  steel:
    density: 7.9 g/cm3
    youngs_modulus: 208 GPa
    poisson_ratio: 0.3

box: {x: 120 um, y: 120 um}

particles:
  insert:
    count: 800
    diameters: [8 um, 10 um, 12 um]
    number_fractions: [0.25, 0.5, 0.25]
    height: 110 um
    min_gap: 0.1 um
    material: am

walls:
  - {name: collector, z: 0, facing: up, material: steel}
  - {name: plate, z: 112 um, facing: down, material: steel}

contacts:
  - between: [am, am]
    model: eepa
    restitution: 0.5
    friction: 0.25
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5
  - between: [am, steel]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.25

process:
  compaction:
    plate: plate
    speed: 0.1 m/s
    stages:
      - {pressure: 10 bar}
      - {hold: 2 us}
      - {pressure: 20 bar}
      - {hold: 2 us}
      - {pressure: 60 bar}
      - {hold: 2 us}

time_step: {rayleigh_fraction: 0.2}
run: {steps: 400000}
output: {every: 1000}
