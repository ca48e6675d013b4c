# The comparisons of caldem with the papers (../../../shared/seeds/) and with
# closed forms that `caldem validate` reruns and reports (docs/validation.md,
# docs/calibration.md). One row per comparison: the scenario, the figure of its
# run (as in a sweep's summary: "F_max [N]", "porosity_at_300_bar", or a number
# of a JSON file the run writes, "structure.json:/porosity/exact"), the paper's
# value with the table or equation it comes from, and the tolerance (in the
# figure's unit, or "N %" of the paper's value). A row runs in --quick and
# --full unless `modes` says otherwise (and `not_run` why).
#
# `scenarios` says how each scenario runs (command: run, generate, or
# run+analyze with the `analyze` arguments) and what --quick changes in it,
# by key path as in `caldem sweep`; the report states each change. Paths are
# relative to this file. Add a row to add a comparison.
caldem_validation: 1

scenarios:
  hertz_impact_pair.yaml: {time: seconds}
  hertz_impact_wall.yaml: {time: seconds}
  restitution_pair.yaml: {time: seconds}
  ../scenarios/gimenez2018_c1.yaml: {command: generate, time: 20 s}
  ../scenarios/gimenez2018_v1.yaml: {command: generate, time: 3 s}
  ../scenarios/gimenez2018_v2.yaml: {command: generate, time: 10 s}
  ../scenarios/ge2022_nmc333.yaml: {command: generate, time: 4 s}
  ../scenarios/schreiner2023_cluster1.yaml:
    command: generate
    time: 2.5 min
    quick:
      set: {electrode.box.x: 125 um, electrode.box.y: 125 um}
      note: a 125 x 125 um footprint instead of 250 x 250 um (a quarter of the particles)
  ../scenarios/gimenez2018_v1_indentation.yaml: {time: 1 min}
  ../scenarios/gimenez2018_c1_indentation.yaml: {time: 10-30 min}
  ../scenarios/gimenez2018_v2_indentation.yaml: {time: 30 min}
  ../scenarios/gimenez2018_c1_indentation_calibrated.yaml: {time: 1.5 min}
  ../scenarios/gimenez2018_v1_indentation_calibrated.yaml: {time: 4 s}
  ../scenarios/gimenez2018_v2_indentation_calibrated.yaml: {time: 1.5 min}
  ../scenarios/ge2022_compaction.yaml:
    time: 15 min
    quick:
      set: {electrode.box.x: 100 um, electrode.box.y: 100 um}
      note: a 100 x 100 um footprint instead of 150 x 150 um (0.44 of the particles)
  ../scenarios/schreiner2023_cluster1_gap.yaml: {time: 5 min (it stops at 8 % compression)}
  ../scenarios/schreiner2023_cluster1_roll.yaml: {time: 5-8.5 days on 2 cores}
  ../scenarios/schreiner2023_cluster1_nip.yaml: {time: about 18 min on 2 cores (estimated)}
  ../scenarios/default.yaml:
    command: run+analyze
    time: 1 min (0.5 um voxels 3 min)
    # Six states along the plate's compaction, and no snapshots.
    set: {output.state_every: 1000, render.snapshot_every: 0}
    analyze: [--what, "porosity,tortuosity", --voxel, 0.5um]
    quick:
      analyze: [--what, "porosity,tortuosity", --voxel, 1um]
      note: tortuosity on 1 um voxels instead of 0.5 um (the exponent comes out steeper; docs/validation.md, refinement)

comparisons:
  # The engine against closed forms: Hertz (Johnson 1985, Contact Mechanics,
  # section 11.4) with R = 5 um, E = 1 GPa, nu = 0.3, rho = 2200 kg/m3,
  # v = 0.1 m/s: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
  # F_max = 4/3 E* sqrt(R*) delta_max^(3/2), t_c = 2.9432 delta_max / v,
  # E* = E / (2 (1 - nu^2)); pair R* = R/2, m* = m/2; wall R* = R, m* = m.
  # The tolerance is the unit tests' (tests/core/contact/hertz_impact_test.cpp).
  - {scenario: hertz_impact_pair.yaml, figure: "peak_overlap [m]", paper: 8.26772 nm, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, delta_max of two spheres (m* = 5.7596e-13 kg, R* = 2.5 um)"}
  - {scenario: hertz_impact_pair.yaml, figure: "peak_normal_force [N]", paper: 0.870795 uN, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, F_max of two spheres"}
  - {scenario: hertz_impact_pair.yaml, figure: "contact_time [s]", paper: 243.335 ns, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, t_c of two spheres", note: "counted in whole steps, 0.8 % each"}
  - {scenario: hertz_impact_pair.yaml, figure: rebound_speed_ratio, paper: 1, tolerance: 0.001,
     cite: "elastic impact: the speed comes back"}
  - {scenario: hertz_impact_wall.yaml, figure: "peak_overlap [m]", paper: 9.49711 nm, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, delta_max of a sphere on a wall of its material (m* = 1.1519e-12 kg, R* = 5 um)"}
  - {scenario: hertz_impact_wall.yaml, figure: "peak_normal_force [N]", paper: 1.51614 uN, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, F_max of a sphere on a wall"}
  - {scenario: hertz_impact_wall.yaml, figure: "contact_time [s]", paper: 279.519 ns, tolerance: 1 %,
     cite: "Johnson 1985 sec. 11.4, t_c of a sphere on a wall"}
  - {scenario: restitution_pair.yaml, figure: rebound_speed_ratio, paper: 0.5, tolerance: 2 %,
     cite: "the set coefficient of restitution e = 0.5 (core/contact/restitution.h)"}

  # The virtual electrodes against the papers' structures.
  - {scenario: ../scenarios/gimenez2018_c1.yaml, figure: "structure.json:/porosity/exact", paper: 0.45,
     tolerance: 0.005, cite: "gimenez2018 table 1, C1 porosity"}
  - {scenario: ../scenarios/gimenez2018_c1.yaml, figure: "structure.json:/thickness/max_top_um [um]",
     paper: 76.50 um, tolerance: 0.5 um, cite: "gimenez2018 table 1, C1 thickness (max z + r, sec. 3.2)"}
  - {scenario: ../scenarios/gimenez2018_v1.yaml, figure: "structure.json:/porosity/exact", paper: 0.59,
     tolerance: 0.005, cite: "gimenez2018 table 1, V1 porosity"}
  - {scenario: ../scenarios/gimenez2018_v1.yaml, figure: "structure.json:/thickness/max_top_um [um]",
     paper: 79.86 um, tolerance: 0.5 um, cite: "gimenez2018 table 1, V1 thickness"}
  - {scenario: ../scenarios/gimenez2018_v2.yaml, figure: "structure.json:/porosity/exact", paper: 0.59,
     tolerance: 0.005, cite: "gimenez2018 table 1, V2 porosity"}
  - {scenario: ../scenarios/gimenez2018_v2.yaml, figure: "structure.json:/thickness/max_top_um [um]",
     paper: 96.43 um, tolerance: 0.5 um, cite: "gimenez2018 table 1, V2 thickness"}
  - {scenario: ../scenarios/ge2022_nmc333.yaml, figure: "structure.json:/porosity/exact", paper: 0.628,
     tolerance: 0.005, cite: "ge2022 table 2, 1 - phi_Par = 1 - 0.372 uncalendered (binder counted as pore)"}
  - {scenario: ../scenarios/schreiner2023_cluster1.yaml, figure: "structure.json:/porosity/exact", paper: 0.43,
     tolerance: 0.005, cite: "schreiner2023 table 2, initial porosity of the simulated bed, 43 %"}
  - {scenario: ../scenarios/schreiner2023_cluster1.yaml, figure: "structure.json:/thickness/buckets_um [um]",
     paper: 49 um, tolerance: 0.5 um, cite: "schreiner2023 table 10, cluster 1 coating thickness (bucket method, sec. 5.2)"}

  # Processes. The indentation tolerances are the paper's experimental
  # standard deviations (table 3).
  - {scenario: ../scenarios/gimenez2018_v1_indentation.yaml, figure: "F_max [N]", paper: 62.71 mN,
     tolerance: 11.56 mN, cite: "gimenez2018 table 3, V1 F_max (experiment, +- 11.56 mN)"}
  - {scenario: ../scenarios/gimenez2018_v1_indentation.yaml, figure: W_el/W_tot, paper: 0.30, tolerance: 0.02,
     cite: "gimenez2018 table 3, V1 W_el/W_tot (experiment, +- 0.02)"}
  - {scenario: ../scenarios/gimenez2018_c1_indentation.yaml, figure: "F_max [N]", paper: 40.05 mN,
     tolerance: 6.47 mN, cite: "gimenez2018 table 3, C1 F_max (experiment, +- 6.47 mN)",
     modes: [full], not_run: 10-30 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_c1_indentation.yaml, figure: W_el/W_tot, paper: 0.33, tolerance: 0.07,
     cite: "gimenez2018 table 3, C1 W_el/W_tot (experiment, +- 0.07)", modes: [full],
     not_run: 10-30 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_v2_indentation.yaml, figure: "F_max [N]", paper: 27.11 mN,
     tolerance: 6.25 mN, cite: "gimenez2018 table 3, V2 F_max (experiment, +- 6.25 mN)",
     modes: [full], not_run: 30 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_v2_indentation.yaml, figure: W_el/W_tot, paper: 0.31, tolerance: 0.03,
     cite: "gimenez2018 table 3, V2 W_el/W_tot (experiment, +- 0.03)", modes: [full],
     not_run: 30 min on 2 cores; --full runs it}
  # The paper's procedure redone: bonds calibrated on C1 (caldem calibrate,
  # docs/validation.md), V1 and V2 predicted with them unchanged. The C1 rows
  # are the fit itself, the V1 and V2 rows the prediction.
  - {scenario: ../scenarios/gimenez2018_c1_indentation_calibrated.yaml, figure: "F_max [N]", paper: 40.05 mN,
     tolerance: 6.47 mN, cite: "gimenez2018 table 3, C1 F_max (experiment); the calibration's target",
     modes: [full], not_run: 1.5 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_c1_indentation_calibrated.yaml, figure: W_el/W_tot, paper: 0.33,
     tolerance: 0.07, cite: "gimenez2018 table 3, C1 W_el/W_tot (experiment); the calibration's target",
     modes: [full], not_run: 1.5 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_v1_indentation_calibrated.yaml, figure: "F_max [N]", paper: 62.71 mN,
     tolerance: 11.56 mN, cite: "gimenez2018 table 3, V1 F_max (experiment), predicted with C1's calibrated bonds"}
  - {scenario: ../scenarios/gimenez2018_v1_indentation_calibrated.yaml, figure: W_el/W_tot, paper: 0.30,
     tolerance: 0.02, cite: "gimenez2018 table 3, V1 W_el/W_tot (experiment), predicted"}
  - {scenario: ../scenarios/gimenez2018_v2_indentation_calibrated.yaml, figure: "F_max [N]", paper: 27.11 mN,
     tolerance: 6.25 mN, cite: "gimenez2018 table 3, V2 F_max (experiment), predicted with C1's calibrated bonds",
     modes: [full], not_run: 1.5 min on 2 cores; --full runs it}
  - {scenario: ../scenarios/gimenez2018_v2_indentation_calibrated.yaml, figure: W_el/W_tot, paper: 0.31,
     tolerance: 0.03, cite: "gimenez2018 table 3, V2 W_el/W_tot (experiment), predicted",
     modes: [full], not_run: 1.5 min on 2 cores; --full runs it}
  # ge2022 gives no uncertainty; 0.01 is this table's choice.
  - {scenario: ../scenarios/ge2022_compaction.yaml, figure: porosity_at_300_bar, paper: 0.601, tolerance: 0.01,
     cite: "ge2022 table 2, 1 - phi_Par = 1 - 0.399 at 300 bar (binder counted as pore)"}
  - {scenario: ../scenarios/ge2022_compaction.yaml, figure: porosity_at_600_bar, paper: 0.570, tolerance: 0.01,
     cite: "ge2022 table 2, 1 - phi_Par = 1 - 0.43 at 600 bar"}
  - {scenario: ../scenarios/ge2022_compaction.yaml, figure: porosity_at_2000_bar, paper: 0.417, tolerance: 0.01,
     cite: "ge2022 table 2, 1 - phi_Par = 1 - 0.583 at 2000 bar"}
  # Table 2's first row of cluster 1 less the 15 um foil (docs/validation.md):
  # a 49 um coating rolled at a 37.23 um gap to 45.32 um. The tolerance is the
  # paper's +- 2 um thickness tolerance of calendering (sec. 4).
  - {scenario: ../scenarios/schreiner2023_cluster1_gap.yaml, figure: "thickness_after_release [m]", paper: 45.32 um,
     tolerance: 2 um, cite: "schreiner2023 table 2, cluster 1 at a 37.23 um gap: 60.32 um less the foil",
     note: "the uniaxial companion of the roll run: the plate to the roll gap"}
  - {scenario: ../scenarios/schreiner2023_cluster1_roll.yaml, figure: "thickness_after_calendering [m]",
     paper: 45.32 um, tolerance: 2 um, cite: "schreiner2023 table 2, cluster 1 at a 37.23 um gap: 60.32 um less the foil",
     modes: [], not_run: "the paper's 9 mm bed and roll pass need 4e12 particle-steps, 5-8.5 days on 2 cores"}
  # The same row through the nip model against the measured thickness: the
  # issue's target is the paper's mean deviation from the experiment, 2.88 um.
  - {scenario: ../scenarios/schreiner2023_cluster1_nip.yaml, figure: "thickness_after_calendering [m]",
     paper: 39.44 um, tolerance: 2.9 um,
     cite: "schreiner2023 table 2, cluster 1 at a 37.23 um gap: 54.44 um measured less the foil",
     modes: [full], not_run: about 18 min on 2 cores; --full runs it}

  # Tortuosity against porosity of compacted random sphere packings.
  - {scenario: ../scenarios/default.yaml, figure: "analysis/series.json:/bruggeman_tau_mean/b", paper: -0.53,
     tolerance: 0.1, cite: "ge2022 sec. 3.3, fig. 13(c): tau = 1.02 eps^-0.53 for its sphere packings (exponent)"}
  - {scenario: ../scenarios/default.yaml, figure: "analysis/series.json:/bruggeman_tau_mean/a", paper: 1.02,
     tolerance: 0.1, cite: "ge2022 sec. 3.3, fig. 13(c): tau = 1.02 eps^-0.53 (prefactor)"}
