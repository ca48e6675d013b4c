# Regression case of the engine (tests/app/regression.cmake): a small
# polydisperse bed compacted by a plate with Hertz-Mindlin, friction and
# rolling friction on every contact. Its final state is stored in
# regression_hertz_final.csv with all digits; the run must reproduce it bit
# for bit on 1 and 2 threads. After an intended change of the results,
# regenerate it with tests/data/update_regression.sh and say why in the commit.
caldem: 1
name: regression-hertz
seed: 777

materials:
  grain: {density: 2200 kg/m3, youngs_modulus: 1 GPa, poisson_ratio: 0.3}
  steel: {density: 7800 kg/m3, youngs_modulus: 210 GPa, poisson_ratio: 0.3}

box: {x: 80 um, y: 80 um}

particles:
  insert:
    count: 450
    diameters: [8 um, 10 um, 12 um]
    number_fractions: [0.25, 0.5, 0.25]
    height: 120 um
    min_gap: 0.08 um
    material: grain

walls:
  - {name: collector, z: 0 um, facing: up, material: steel}
  - name: plate
    z: 120 um
    facing: down
    material: steel
    motion:
      - {velocity: -2 m/s, steps: 3200}
      - {velocity: 0.5 m/s, steps: 800}

contacts:
  - {between: [grain, grain], model: hertz_mindlin, restitution: 0.5, friction: 0.4, rolling_friction: 0.05}
  - {between: [grain, steel], model: hertz_mindlin, restitution: 0.5, friction: 0.3, rolling_friction: 0.02}

time_step: {rayleigh_fraction: 0.2}
run: {steps: 4000}
output: {every: 1000}
neighbor: {skin: 1 um}
