# Flat-punch nanoindentation of gimenez2018 anode V2 with the bonds read
# as LIBES's bond_gran (`reading: libes`: a total normal force E A (L - L0)/L0,
# alpha = 0.95 per step on shear and moments only) at E_b = G_b = 300 MPa,
# the value that fits C1's F_max (docs/validation.md, "the libes reading,
# calibrated and used"); otherwise as gimenez2018_v2_indentation_calibrated.yaml.
# Measured: F_max 15.6 mN, W_el/W_tot 0.92 (80 021 steps, 19.5 min on one thread of the shared machine; predicted).
# Table 3's W_el/W_tot of about 0.3 is out of this reading's reach.
#
# gimenez2018 anode V2: MCMB graphite with SBR/CMC binder, 92:08 wt%, coating
# 96.43 um, porosity 0.59, x10,3 / x50,3 / x90,3 = 4.03 / 5.99 / 8.94 um
# (table 1), on a 150 um x 150 um periodic section (§4.2). Bonds by eqs. 6-7,
# f_b calibrated to the binder volume (§3.1).
# Assumption (not in the paper): SBR/CMC density 1.2 g/cm3 (SBR 0.96, CMC 1.59,
# 1:1 by mass), needed to turn 8 wt% into a binder volume.
caldem: 1
name: gimenez2018-v2-indentation-libes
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
  thickness: 96.43 um
  porosity: 0.59
  finish: plate
  phases:
    - name: graphite
      material: mcmb
      mass_fraction: 0.92
      size: {x10: 4.03 um, x50: 5.99 um, x90: 8.94 um, classes: 5}
    - name: sbr_cmc
      mass_fraction: 0.08
      density: 1.2 g/cm3
      implicit: true
  # f_b calibrated to the binder volume (the paper reports f_b = 0.42; give
  # 'factor: 0.42' to use it, and the bond probability is calibrated instead).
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
      reading: libes
      normal_modulus: 300 MPa
      shear_modulus: 300 MPa
      tensile_strength: 1 GPa
      shear_strength: 1 GPa
      damping: 0.95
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
