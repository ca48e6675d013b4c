# ge2022-like uniaxial compaction (§2.3, table 2, fig. 7): the NMC-333
# cathode of ge2022_nmc333.yaml (AM solids fraction 0.372 uncalendered) with
# the EEPA contact (eqs. 3-16, n = 1.5) and parallel bonds (eqs. 17-26,
# k_b = 1.5e14 N/m3, sigma = 3e8 Pa, §2.3), compacted by a steel plate to
# 300, 600 and 2000 bar with holds, then released. Compare the porosity at
# each pressure in compaction.csv with table 2 (phi_Par 0.399 / 0.43 / 0.583).
# Assumptions (not in the paper): the plasticity ratio lambda_p = 0.5 and no
# adhesion (ge2022 does not give its EEPA parameters); the plate moves at
# 0.2 m/s instead of 0.01 m/s (the inertial number under load is written to
# summary.json); the XCT structure is replaced by a generated one (see
# ge2022_nmc333.yaml). Generates the electrode (4-7 s), then runs the
# compaction: 2000 bar is reached after ~350 000 steps and the run ends between
# 500 000 steps and the cap of 700 000: 15-45 min on 2 cores, estimated from
# 30 000 steps (3.9 ms of CPU time a step with 2 threads, at the start). The bonded
# bed follows the rising plate for a long time, so the release may end at
# the cap with the plate still touching (docs/validation.md).
caldem: 1
name: ge2022-compaction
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
  steel:
    density: 7900 kg/m3
    youngs_modulus: 208 GPa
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
  - name: plate
    z: 200 um
    facing: down
    material: steel

contacts:
  - between: [nmc333, nmc333]
    model: eepa
    restitution: 0.5
    friction: 0.25
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5
    bond:
      model: parallel_bond
      normal_stiffness: 1.5e14 N/m3
      shear_stiffness: 1.5e14 N/m3
      tensile_strength: 300 MPa
      shear_strength: 300 MPa
      damping: 1
  - between: [nmc333, aluminium]
    model: eepa
    restitution: 0.5
    friction: 0.25
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5
  - between: [nmc333, steel]
    model: eepa
    restitution: 0.5
    friction: 0.25
    rolling_friction: 0.01
    exponent: 1.5
    plasticity_ratio: 0.5

process:
  compaction:
    plate: plate
    speed: 0.2 m/s
    stages:
      - {pressure: 300 bar}
      - {hold: 2 us}
      - {pressure: 600 bar}
      - {hold: 2 us}
      - {pressure: 2000 bar}
      - {hold: 2 us}

time_step: {rayleigh_fraction: 0.2}
run: {steps: 700000}
output: {every: 500}
