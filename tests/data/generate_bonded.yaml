# A small bonded electrode for the generate-then-run test (tests/app/generate_run.cmake):
# gimenez2018's Hertzian bonds on a 40 um x 40 um section, a few steps.
caldem: 1
name: generate-bonded
seed: 5
materials:
  graphite: {density: 2.2 g/cm3, youngs_modulus: 0.45 GPa, poisson_ratio: 0.3}
  copper: {density: 8.96 g/cm3, youngs_modulus: 110 GPa, poisson_ratio: 0.34}
electrode:
  box: {x: 40 um, y: 40 um}
  thickness: 30 um
  porosity: 0.55
  phases:
    - name: graphite
      material: graphite
      mass_fraction: 0.96
      size: {diameters: [5 um, 8 um], volume_fractions: [0.4, 0.6]}
    - {name: binder, mass_fraction: 0.04, density: 1.2 g/cm3, implicit: true}
  growth: {steps: 1500}
  bonds: {criterion: gimenez2018}
walls:
  - {name: collector, z: 0, facing: up, material: copper}
contacts:
  - between: [graphite, graphite]
    model: hertz_mindlin
    restitution: 0.25
    bond:
      model: hertzian_bond
      normal_stiffness: 13.5e10 N/m3
      shear_stiffness: 13.5e10 N/m3
      tensile_strength: 1 GPa
      shear_strength: 1 GPa
  - {between: [graphite, copper], model: hertz_mindlin, restitution: 0.25}
run: {steps: 20}
output: {every: 10}
