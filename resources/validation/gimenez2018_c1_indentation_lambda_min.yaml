# Flat-punch nanoindentation of gimenez2018 anode C1 with the bond radius
# of the LIGGGHTS-WITH-BONDS bond_gran, lambda min(r_i, r_j) with lambda = 1
# (`radius: min`), on the bonds of eq. 7's binder volume (the factor f_b that
# `caldem generate` calibrates for this electrode with eq. 7's radius, given,
# and probability 1: the same bonds, wider). S_b is C1's calibrated 2.731e13
# N/m3 over 3.117, the ratio of C1's summed bond areas under the two radii;
# the relaxation time is C1's calibrated 59.88 us; otherwise as
# gimenez2018_c1_indentation_calibrated.yaml (docs/validation.md, "the bond
# radius lambda min").
# Measured: F_max 41.61 mN, W_el/W_tot 0.331 (46 982 steps, 151 s with 2 threads; S_b is the calibrated one scaled, not refitted).
#
# gimenez2018 anode C1 (calibration electrode): MCMB graphite with SBR/CMC
# binder, 96:04 wt%, coating 76.50 um, porosity 0.45, x10,3 / x50,3 / x90,3 =
# 4.03 / 5.99 / 8.94 um (table 1), particle parameters of table 2, on a
# 150 um x 150 um periodic section (§4.1). The binder is implicit: bonds by
# eqs. 6-7, f_b calibrated to the binder volume (§3.1).
# Assumption (not in the paper): SBR/CMC density 1.2 g/cm3 (SBR 0.96, CMC 1.59,
# 1:1 by mass), needed to turn 4 wt% into a binder volume.
caldem: 1
name: gimenez2018-c1-indentation-lambda-min
seed: 2018

materials:
  mcmb:
    density: 2.2 g/cm3
    youngs_modulus: 0.45 GPa
    poisson_ratio: 0.30
  copper:
    density: 8.96 g/cm3
    youngs_modulus: 110 GPa
    poisson_ratio: 0.34
  steel:
    density: 7.85 g/cm3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.30

electrode:
  box: {x: 150 um, y: 150 um}
  thickness: 76.50 um
  porosity: 0.45
  finish: plate
  phases:
    - name: graphite
      material: mcmb
      mass_fraction: 0.96
      size: {x10: 4.03 um, x50: 5.99 um, x90: 8.94 um, classes: 5}
    - name: sbr_cmc
      mass_fraction: 0.04
      density: 1.2 g/cm3
      implicit: true
  # f_b calibrated to the binder volume (the paper reports f_b = 0.24; give
  # 'factor: 0.24' to use it, and the bond probability is calibrated instead).
  bonds: {criterion: gimenez2018, factor: 0.2131468363577369, probability: 1, radius: min, radius_multiplier: 1}

walls:
  - name: collector
    z: 0 um
    facing: up
    material: copper

contacts:
  - between: [mcmb, mcmb]
    model: hertz_mindlin
    restitution: 0.25
    friction: 0
    bond:
      model: hertzian_bond
      reading: relaxation
      normal_stiffness: 8.7622e+12 N/m3
      shear_stiffness: 8.7622e+12 N/m3
      tensile_strength: 1 GPa
      shear_strength: 1 GPa
      relaxation_time: 59.878531 us
  - between: [mcmb, copper]
    model: hertz_mindlin
    restitution: 0.25
    friction: 0
  - between: [mcmb, steel]
    model: hertz_mindlin
    restitution: 0.25
    friction: 0

process:
  indentation:
    diameter: 100 um
    depth_fraction: 0.1
    speed: 0.05 m/s
    material: steel

time_step: {rayleigh_fraction: 0.2}
run: {steps: 2000000}
output: {every: 200}
