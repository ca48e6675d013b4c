# A short uniaxial compaction with pictures: 1200 spheres (8/10/12 um) in a
# 120 x 120 um periodic cell pressed by a plate at 2 m/s, with PNG snapshots
# every 1000 steps from two views (particles by displacement; the strong
# force-chain network, ge2022 fig. 9), a movie of each view, ParaView files
# every 2000 steps and plots of the time series. Runs in 3-6 s on 2 cores (6.1 s of CPU time with
# 2 threads, pictures included).
caldem: 1
name: compaction-snapshots
seed: 7

materials:
  grain:
    density: 2200 kg/m3
    youngs_modulus: 1 GPa
    poisson_ratio: 0.3
  steel:
    density: 7800 kg/m3
    youngs_modulus: 210 GPa
    poisson_ratio: 0.3

box: {x: 120 um, y: 120 um}

particles:
  insert:
    count: 1200
    diameters: [8 um, 10 um, 12 um]
    number_fractions: [0.25, 0.5, 0.25]
    height: 140 um
    min_gap: 0.08 um
    material: grain

walls:
  - name: collector
    z: 0 um
    facing: up
    material: steel
  - name: plate
    z: 140 um
    facing: down
    material: steel
    motion:
      - {velocity: -2 m/s, steps: 4000}

contacts:
  - between: ["*", "*"]
    model: hertz_mindlin
    restitution: 0.5
    friction: 0.4

time_step: {rayleigh_fraction: 0.2}
run: {steps: 4000}
output: {every: 200}
neighbor: {skin: 2 um}

render:
  snapshot_every: 1000
  size: [1200, 800]
  paraview_every: 2000
  movie: {fps: 5}             # movies/<view>.mp4 of the snapshots (ffmpeg); format: gif for a GIF
  views:
    - name: iso
      camera: iso
      color_by: displacement
      color_map: viridis
    - name: chains
      camera: front
      layers: [force_chains, tools, box, annotation]
      chain_threshold: 1.0
