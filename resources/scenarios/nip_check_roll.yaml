# The nip model checked against the full roll (issue 32, docs/validation.md):
# a cohesive bed small and soft enough that a whole roll pass is affordable.
# This file is the full roll: a 100 um x 100 um element of a generated
# electrode-like bed (one phase of 8-13 um spheres, EEPA with plasticity ratio 0.85,
# elastic parallel bonds) repeated 60 times into a 6 mm bed, rolled once by a
# 50 mm roll without slip at 10 m/s. nip_check_nip.yaml runs the same element
# through the same nip. Compare the thickness after springback in
# thickness_profile.csv over 1.5-3.3 mm (away from the bed's start and from
# where the roll stands at the end) with the nip's thickness_after_springback.
# 22 850 spheres: runs in 15-20 min on 2 cores (161 002 steps,
# 1 199 s of CPU time with 2 threads).
caldem: 1
name: nip-check-roll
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
  repeat_x: 50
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
  roll:
    radius: 50 mm
    gap: 32 um
    line_speed: 10 m/s
    travel: 5.1 mm        # from clear of the bed until the axis is over 4.2 mm
    material: steel
    buckets: 50           # 100 um strips, the element's length

time_step: {rayleigh_fraction: 0.2}
run: {steps: 2000000}
output: {every: 2000}
