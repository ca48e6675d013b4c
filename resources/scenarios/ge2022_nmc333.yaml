# An NMC-333 cathode like ge2022 (§2.3): NMC-333 : carbon black : PVDF =
# 90 : 5 : 5 wt%, uncalendered, AM solids fraction 0.372 (table 2, 0 bar);
# carbon black (2.0 g/cm3) and PVDF (1.78 g/cm3) as in eq. 40 are implicit in
# parallel bonds by eqs. 27-28 (lambda_b = 0.5), zeta_b calibrated to their
# volume (the paper used zeta_b = 1.67). Particle parameters of table 1.
# Assumptions (not in the paper): ge2022 imported an XCT subdomain of 5106
# particles whose box and size distribution (Fig. 1c) are not tabulated; here a
# 150 um x 150 um x 80 um section and x10,3 / x50,3 / x90,3 = 5 / 9 / 15 um.
caldem: 1
name: ge2022-nmc333
seed: 2022

materials:
  nmc333:
    density: 4750 kg/m3
    youngs_modulus: 144 GPa
    poisson_ratio: 0.25
  aluminium:
    density: 2700 kg/m3
    youngs_modulus: 68.9 GPa
    poisson_ratio: 0.3

electrode:
  box: {x: 150 um, y: 150 um}
  thickness: 80 um
  solids_fraction: 0.372
  finish: plate
  phases:
    - name: nmc333
      material: nmc333
      mass_fraction: 0.90
      # The size classes of the run in docs/validation.md: the least-squares log-normal
      # with number-preserving diameters (their x10,3 lies below the recipe's; the
      # default, exact fit with volume-median classes, keeps x10 / x50 / x90).
      size: {x10: 5 um, x50: 9 um, x90: 15 um, classes: 5, fit: log_normal, class_diameter: number_preserving}
    - name: carbon_black
      mass_fraction: 0.05
      density: 2.0 g/cm3
      implicit: true
    - name: pvdf
      mass_fraction: 0.05
      density: 1.78 g/cm3
      implicit: true
  bonds: {criterion: ge2022, radius_multiplier: 0.5}

walls:
  - name: collector
    z: 0 um
    facing: up
    material: aluminium

contacts:
  - {between: [nmc333, nmc333], model: hertz_mindlin, restitution: 0.5, friction: 0.25, rolling_friction: 0.01}
  - {between: [nmc333, aluminium], model: hertz_mindlin, restitution: 0.5, friction: 0.25, rolling_friction: 0.01}

time_step: {rayleigh_fraction: 0.2}
run: {steps: 1000}
