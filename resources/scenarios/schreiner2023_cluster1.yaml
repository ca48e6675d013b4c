# schreiner2023 cluster 1, the electrode model before calendering (§5.1):
# NMC-622 with explicit conductive additive-binder matrix (CBD) spheres of
# 3.4 um and 1.7 g/cm3, 95.5:4.5 wt%, a 250 um x 250 um periodic section, a
# 49 um coating at porosity 0.43 (tables 3-4, 10), truncated with the cutoff
# criterion of §5.1. Materials of table 5, restitution and friction of table 6
# (Hertz-Mindlin here; the EEPA and bond laws are separate models).
# Assumption (not in the paper): the NMC-622 size distribution. The paper used
# its SLS measurement but gives only the extremes (3.4 and 20 um); a log-normal
# with x10,3 / x50,3 / x90,3 = 5 / 10 / 17 um is assumed.
caldem: 1
name: schreiner2023-cluster1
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

electrode:
  box: {x: 250 um, y: 250 um}
  thickness: 49 um
  porosity: 0.43
  finish: cutoff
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

walls:
  - name: foil
    z: 0 um
    facing: up
    material: aluminium

contacts:
  - {between: [nmc622, nmc622], model: hertz_mindlin, restitution: 0.5, friction: 0.4374, rolling_friction: 0.01}
  - {between: [cbd, nmc622], model: hertz_mindlin, restitution: 0.2, friction: 0.3817, rolling_friction: 0.01}
  - {between: [cbd, cbd], model: hertz_mindlin, restitution: 0.5, friction: 1.5, rolling_friction: 0.01}
  - {between: [nmc622, aluminium], model: hertz_mindlin, restitution: 0.5, friction: 1.5, rolling_friction: 0.01}
  - {between: [cbd, aluminium], model: hertz_mindlin, restitution: 0.5, friction: 1.5, rolling_friction: 0.01}

time_step: {rayleigh_fraction: 0.2}
run: {steps: 1000}
