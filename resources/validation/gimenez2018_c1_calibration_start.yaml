# The start of the calibration of gimenez2018 C1 (docs/validation.md, "the
# paper's calibration redone"): gimenez2018_c1_indentation.yaml with the
# bonds read as `relaxation` (a relaxation time instead of the per-step
# alpha), the punch at 0.05 m/s, and S_b and the relaxation time at the
# search's start values. Run with the target gimenez2018_c1_target.csv:
#   caldem calibrate gimenez2018_c1_calibration_start.yaml \
#     --target gimenez2018_c1_target.csv \
#     --free "contacts[0].bond.normal_stiffness,contacts[0].bond.shear_stiffness=[1e12 N/m3,5e13 N/m3]" \
#     --free "contacts[0].bond.relaxation_time=[10 us,2 ms]" \
#     --jobs 2 --threads 1 --starts 2 --max-runs 36 --stop-at 2.5e-4 --out cal
# 35 runs of 2.5-3 min on one core each: about 1 h on 2 cores (measured).
#
# gimenez2018 anode C1 (calibration electrode): MCMB graphite with SBR/CMC
# binder, 96:04 wt%, coating 76.50 um, porosity 0.45, x10,3 / x50,3 / x90,3 =
# 4.03 / 5.99 / 8.94 um (table 1), particle parameters of table 2, on a
# 150 um x 150 um periodic section (§4.1). The binder is implicit: bonds by
# eqs. 6-7, f_b calibrated to the binder volume (§3.1).
# Assumption (not in the paper): SBR/CMC density 1.2 g/cm3 (SBR 0.96, CMC 1.59,
# 1:1 by mass), needed to turn 4 wt% into a binder volume.
caldem: 1
name: gimenez2018-c1-calibration-start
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
  bonds: {criterion: gimenez2018}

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
      normal_stiffness: 1.2e13 N/m3
      shear_stiffness: 1.2e13 N/m3
      tensile_strength: 1 GPa
      shear_strength: 1 GPa
      relaxation_time: 55 us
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
