# schreiner2023 cluster 1 calendered by a roll segment (§5.2, process model):
# the 49 um NMC-622 coating with explicit carbon-binder (CBD) spheres of
# cluster 1 (tables 3-4, 10) as a volume element of 500 um x 250 um repeated
# 18 times along x into a 9 mm bed, rolled once by a segment of the 400 mm
# (diameter) roll at table 2's gap, 30 m/s forward and 150 rad/s.
#
# Table 2 gives thicknesses with the 15 um aluminium foil (experimental
# section: 64 / 86 / 97 / 109 / 117 / 130 um = the coatings of table 10 plus
# 15 um). caldem's collector is the plane z = 0 (the foil does not deform in
# the paper either), so the cluster 1 row (64 um, gap 52.23 um, 60.32 um after
# calendering) reads here as a 49 um coating, a gap of 37.23 um, and 45.32 um
# expected after calendering.
#
# Contact laws: EEPA (tables 6-8) with the process model's changes (footnotes
# d, E, F and §5.2: plasticity ratio 0.5 for BB, BN, NN, NF, NR; pull-off
# force -75 uN for BF and NF), parallel bonds of table 9 with its bonded disk
# radii R^D. Assumptions (not in the paper): the NMC-622 size distribution
# (x10/x50/x90 = 5/10/17 um, only its extremes 3.4 and 20 um are given), bonds
# between the spheres that touch after generation (ge2022 criterion with a
# factor 1.01; the paper refers to Schreiner et al. 2022 for its bonding),
# the bed finished by a plate to table 2's 43 % porosity.
#
# Time: not a run for 2 cores. Table 9's NMC-NMC shear stiffness
# (4.78e15 N/m3 over pi (6.5 um)^2) makes the bonds the stiffest springs of the
# bed: caldem's bond check asks for a step of at most 6.1e-11 s (the paper ran
# at 9.73e-11 s); 10.5 mm at 30 m/s is then 6.1e6 steps of ~7e5 particles,
# ~4e12 particle-steps, 5-8.5 days on 2 cores, estimated from 600-1 500
# steps with the roll still clear of the bed (docs/validation.md). The
# uniaxial companion `schreiner2023_cluster1_gap.yaml` compacts one element
# with the same laws in minutes, and shows that these parameters let small
# spheres sink into the foil long before the gap.
caldem: 1
name: schreiner2023-cluster1-roll
seed: 2023

materials:
  nmc622:
    density: 4.74 g/cm3
    youngs_modulus: 9.94e8 Pa
    poisson_ratio: 0.30
  cbd:
    density: 1.70 g/cm3
    youngs_modulus: 2.84e9 Pa
    poisson_ratio: 0.30
  aluminium:
    density: 2.70 g/cm3
    youngs_modulus: 70 GPa
    poisson_ratio: 0.34
  steel:
    density: 7.85 g/cm3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.28

electrode:
  box: {x: 500 um, y: 250 um}
  thickness: 49 um
  porosity: 0.43
  finish: plate
  repeat_x: 18
  phases:
    - name: nmc622
      material: nmc622
      mass_fraction: 0.955
      # The size classes of the run in docs/validation.md: the least-squares log-normal
      # with number-preserving diameters (their x10,3 lies below the recipe's; the
      # default, exact fit with volume-median classes, keeps x10 / x50 / x90).
      size: {x10: 5 um, x50: 10 um, x90: 17 um, classes: 5, fit: log_normal, class_diameter: number_preserving}
    - name: cbd
      material: cbd
      mass_fraction: 0.045
      binder: true
      size: {diameter: 3.4 um}
  bonds: {criterion: ge2022, factor: 1.01}

walls:
  - name: foil
    z: 0 um
    facing: up
    material: aluminium

contacts:
  # particle-particle: tables 6 and 7, lambda_p 0.5 (footnote d), bonds table 9
  - between: [cbd, cbd]
    model: eepa
    restitution: 0.5
    friction: 1.5
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.5
    pull_off_force: 0 uN
    surface_energy: 60 J/m2
    tensile_exponent: 2.5
    tangential_stiffness_multiplier: 0.4
    bond: {model: parallel_bond, normal_stiffness: 1.0e14 N/m3, shear_stiffness: 1.0e14 N/m3,
           tensile_strength: 1.0e8 Pa, shear_strength: 1.0e8 Pa, radius: 1.5 um}
  - between: [cbd, nmc622]
    model: eepa
    restitution: 0.2
    friction: 0.3817
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.5
    pull_off_force: 0 uN
    surface_energy: 20 J/m2
    tensile_exponent: 2.5
    tangential_stiffness_multiplier: 0.4
    bond: {model: parallel_bond, normal_stiffness: 1.0e14 N/m3, shear_stiffness: 1.0e14 N/m3,
           tensile_strength: 1.0e8 Pa, shear_strength: 1.0e8 Pa, radius: 1.5 um}
  - between: [nmc622, nmc622]
    model: eepa
    restitution: 0.5
    friction: 0.4374
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.5
    pull_off_force: 0 uN
    surface_energy: 5 J/m2
    tensile_exponent: 2.5
    tangential_stiffness_multiplier: 0.4
    bond: {model: parallel_bond, normal_stiffness: 1.08e12 N/m3, shear_stiffness: 4.78e15 N/m3,
           tensile_strength: 1.24e9 Pa, shear_strength: 5.54e9 Pa, radius: 6.5 um}
  # particle-geometry: tables 6 and 8 with footnotes E (f0 -75 uN on the foil) and F (lambda_p 0.5)
  - between: [cbd, aluminium]
    model: eepa
    restitution: 0.5
    friction: 1.5
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.1
    pull_off_force: -75 uN
    surface_energy: 20 J/m2
    tensile_exponent: 1
    tangential_stiffness_multiplier: 0.4
  - between: [nmc622, aluminium]
    model: eepa
    restitution: 0.5
    friction: 1.5
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.5
    pull_off_force: -75 uN
    surface_energy: 0 J/m2
    tensile_exponent: 3
    tangential_stiffness_multiplier: 0.4
  - between: [cbd, steel]
    model: eepa
    restitution: 0.2
    friction: 0.2
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0
    pull_off_force: 0 uN
    surface_energy: 5 J/m2
    tensile_exponent: 2.5
    tangential_stiffness_multiplier: 0.4
  - between: [nmc622, steel]
    model: eepa
    restitution: 0.2
    friction: 0.2
    rolling_friction: 0.01
    exponent: 1
    plasticity_ratio: 0.5
    pull_off_force: 0 uN
    surface_energy: 0 J/m2
    tensile_exponent: 3
    tangential_stiffness_multiplier: 0.4

process:
  roll:
    radius: 200 mm
    gap: 37.23 um
    line_speed: 30 m/s
    angular_velocity: 150 rad/s
    travel: 10.5 mm      # from clear of the bed until the axis is over 8.3 mm
    material: steel
    buckets: 90          # 0.1 mm strips as the paper's evaluation

time_step: {rayleigh_fraction: 0.008}  # the NMC-NMC bonds (table 9) need <= 6.1e-11 s
run: {steps: 5000000}
output: {every: 20000, state_every: 200000}
