# The nip model checked against the full roll (issue 32, docs/validation.md):
# the element of nip_check_roll.yaml (100 um x 100 um, generated from the
# same recipe and seed) travelling at 10 m/s through the nip of the same
# 50 mm roll at the same gap, without slip, then springing back free for
# 100 us, about as long as the bed behind the full roll has relaxed.
# Runs in 8-15 s on 2 cores (87 429 steps, 11.0 s of CPU time with 2 threads).
caldem: 1
name: nip-check-nip
seed: 32

materials:
  grain:
    density: 2.5 g/cm3
    youngs_modulus: 5 GPa
    poisson_ratio: 0.3
  aluminium:
    density: 2.70 g/cm3
    youngs_modulus: 70 GPa
    poisson_ratio: 0.34
  steel:
    density: 7.85 g/cm3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.28

electrode:
  box: {x: 100 um, y: 100 um}
  thickness: 40 um
  porosity: 0.45
  finish: plate
  phases:
    - name: grain
      material: grain
      mass_fraction: 1.0
      size: {x10: 8 um, x50: 10 um, x90: 13 um, classes: 4}
  bonds: {criterion: ge2022, factor: 1.05}

walls:
  - name: collector
    z: 0 um
    facing: up
    material: aluminium
  - name: roll
    z: 60 um
    facing: down
    material: steel

contacts:
  - between: [grain, grain]
    model: eepa
    restitution: 0.5
    friction: 0.4
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.85
    bond: {model: parallel_bond, normal_stiffness: 1e13 N/m3, shear_stiffness: 1e13 N/m3,
           tensile_strength: 50 MPa, shear_strength: 50 MPa}
  - between: [grain, aluminium]   # the foil holds the bed (there is no gravity)
    model: eepa
    restitution: 0.5
    friction: 0.4
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5
    pull_off_force: -20 uN
  - between: [grain, steel]
    model: eepa
    restitution: 0.5
    friction: 0.4
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5

process:
  nip:
    plate: roll
    radius: 50 mm
    gap: 32 um
    web_speed: 10 m/s
    springback_time: 100 us
    buckets: 1            # the element is one 100 um strip

time_step: {rayleigh_fraction: 0.2}
run: {steps: 2000000}
output: {every: 500}
