# caldem built-in default: a loose polydisperse film (8/10/12 um spheres, the
# peer benchmark's recipe on a smaller footprint) compacted by a plate at
# 2 m/s from a solids fraction of 0.36 to about 0.6, then pressed slowly at
# 0.02 m/s. Runs in 2-4 s on 2 cores (4.4 s of CPU time with 2 threads).
caldem: 1
name: default-compaction
seed: 20240611

materials:
  grain:
    density: 2200 kg/m3
    youngs_modulus: 1 GPa
    poisson_ratio: 0.3
  steel:
    density: 7800 kg/m3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.3

box: {x: 160 um, y: 160 um}

particles:
  insert:
    count: 1800
    diameters: [8 um, 10 um, 12 um]
    number_fractions: [0.25, 0.5, 0.25]
    height: 120 um
    min_gap: 0.08 um
    material: grain

walls:
  - name: collector
    z: 0 um
    facing: up
    material: steel
  - name: plate
    z: 120 um
    facing: down
    material: steel
    motion:
      - {velocity: -2 m/s, steps: 3700}
      - {velocity: -0.02 m/s, steps: 2300}

contacts:
  - between: [grain, grain]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.4
  - between: [grain, steel]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.4

time_step: {rayleigh_fraction: 0.2}
run: {steps: 6000}
output: {every: 200}
neighbor: {skin: 2 um}

# Offscreen PNG snapshots (OSMesa, no display needed) at the start, after the
# fast compaction and at the end, from two views: the particles coloured by
# their displacement, and the strong force-chain network.
render:
  snapshot_every: 3000
  size: [1200, 800]
  views:
    - name: iso
      camera: iso
      color_by: displacement
      color_map: viridis
    - name: chains
      camera: front
      layers: [force_chains, box, annotation]
      chain_threshold: 1.0
