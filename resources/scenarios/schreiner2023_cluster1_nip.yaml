# schreiner2023 cluster 1 through the nip of the 400 mm roll (issue 32): the
# electrode model of cluster 1 (table 10: 49 um coating, 43 % porosity, NMC-622
# with explicit carbon-binder spheres) as one periodic element of the web,
# carried at the paper's 30 m/s (its roll segment: 30 m/s forward, 150 rad/s x
# 0.2 m, no slip) through the nip of a 200 mm-radius roll at table 2's gap,
# then springing back free (`process: nip`, docs/scenario.md; checked against
# a full roll pass within 0.09 um, docs/validation.md).
#
# Table 2's thicknesses include the 15 um foil (caldem's collector is the plane
# z = 0): the first row, 64 um at a 52.23 um gap to 60.32 um (paper's
# simulation; 54.44 um measured), is a 49 um coating at a 37.23 um gap, 45.32 um
# expected (39.44 um measured). The sweep below holds all 12 rows of table 2
# (six coatings x two gaps, the same material):
#   caldem sweep resources/scenarios/schreiner2023_cluster1_nip.yaml --threads 2 --out table2
#
# Contact laws: those of schreiner2023_cluster1_gap.yaml (tables 6-9 with the
# process model's changes), with one reading: the linear EEPA's loading
# stiffness is k1 = 2 E* R* (R* = R on the foil and the roll), the linear
# branch of the Edinburgh model in LIGGGHTS (normal_model_edinburgh.h,
# contributed from the University of Edinburgh, where the EEPA was made), not
# ge2022 eq. 5 as printed (2 E* R* / 4, whose n > 1 branch is misprinted too).
# Neither reading keeps small spheres out of the foil: table 2's gaps ask the
# bed for 75 % solids (this row) to 119 % (four rows have gaps at or below the
# coating's solid thickness), beyond what rigid spheres pack, and the overlaps
# follow the compression, not k1 (docs/validation.md, schreiner2023: the foil).
# So overlaps beyond half the smaller radius are counted, not a stop (EDEM has
# no such check).
#
# The element is 100 x 100 um (3 182 spheres, 6 451 bonds), not the paper's
# 500 x 250 um: the time step is set by table 9's NMC-NMC bonds (5.8e-11 s) and
# the roll touches the element over about 4 mm (2.2 mm to the gap, 1.8 mm
# after it), so one pass with its 10 us of springback is about 2.5e6 steps.
# Time: about 18 min on 2 cores, estimated from 2 247 447 of its 2 647 447
# steps, resumed at step 400 000, at 0.79 ms of CPU time each (1 766 s, 2
# threads, 15 min 46 s on the quiet machine); the thicker rows of the sweep
# cost up to 4.9 times as much (about 11 h on 2 cores for all 12). That the
# thickness does not depend on the element's size is not shown yet
# (docs/validation.md).
caldem: 1
name: schreiner2023-cluster1-nip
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
  box: {x: 100 um, y: 100 um}
  thickness: 49 um
  porosity: 0.43
  finish: plate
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
  - name: roll
    z: 60 um
    facing: down
    material: steel

contacts:
  # particle-particle: tables 6 and 7, lambda_p 0.5 (footnote d), bonds table 9
  - between: [cbd, cbd]
    model: eepa
    linear_stiffness_factor: 2   # k1 = 2 E* R* (n = 1), see the header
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
    linear_stiffness_factor: 2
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
    linear_stiffness_factor: 2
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
    linear_stiffness_factor: 2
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
    linear_stiffness_factor: 2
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
    linear_stiffness_factor: 2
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
    linear_stiffness_factor: 2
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
  nip:
    plate: roll
    radius: 200 mm        # the 400 mm roll of the EA 102 calender (§4.1, §5.2)
    gap: 37.23 um         # table 2, cluster 1, first row: 52.23 um less the 15 um foil
    web_speed: 30 m/s     # the paper's roll segment: 30 m/s forward, 150 rad/s x 0.2 m
    slip: 0
    springback_time: 10 us

time_step: {rayleigh_fraction: 0.008}  # the NMC-NMC bonds (table 9) need <= 6.1e-11 s
checks: {max_overlap_fraction: 0.5, on_overlap: warn}
run: {steps: 8000000}  # a cap: the thickest row of the sweep needs about 4.9e6
output: {every: 2000, state_every: 200000}
sweep:
  mode: zip
  set:
    # table 2 less the 15 um foil: coating before (table 10) and roll gap
    electrode.thickness: [49 um, 49 um, 71 um, 71 um, 82 um, 82 um, 94 um, 94 um, 102 um, 102 um, 115 um, 115 um]
    process.nip.gap: [37.23 um, 31.14 um, 47.51 um, 40.40 um, 51.11 um, 48.19 um, 67.00 um, 53.81 um, 63.81 um,
                      48.81 um, 76.51 um, 63.18 um]
