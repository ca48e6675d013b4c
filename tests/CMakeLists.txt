find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit and physics tests of the core.
add_executable(core_tests
  core/bond/parallel_bond_test.cpp
  core/bond/bond_reading_test.cpp
  core/contact/eepa_test.cpp
  core/contact/hertz_impact_test.cpp
  core/contact/linear_spring_test.cpp
  core/contact/rigid_wall_test.cpp
  core/engine/gravity_test.cpp
  core/contact/restitution_test.cpp
  core/contact/oblique_impact_test.cpp
  core/contact/registry_test.cpp
  core/engine/periodic_contact_test.cpp
  core/engine/overlap_check_test.cpp
  core/engine/energy_test.cpp
  core/engine/heat_test.cpp
  core/engine/determinism_test.cpp
  core/engine/parallel_test.cpp
  core/engine/resume_test.cpp
  core/engine/neighbor_test.cpp
  core/engine/wall_motion_test.cpp
  core/engine/time_step_test.cpp
  core/math/flags_test.cpp
  core/model/state_test.cpp
  core/io/units_test.cpp
  core/process/process_test.cpp
  core/process/nip_test.cpp
  core/process/process_registry_test.cpp
  core/io/scenario_errors_test.cpp
  core/io/docs_yaml_test.cpp
  core/io/example_times_test.cpp
  core/analysis/porosity_test.cpp
  core/analysis/thickness_test.cpp
  core/analysis/microstructure_test.cpp
  core/analysis/tortuosity_test.cpp
  core/io/state_file_test.cpp
  core/io/hostile_input_test.cpp
  core/generate/bonds_test.cpp
  core/generate/generation_test.cpp
  core/generate/size_distribution_test.cpp
  core/study/sweep_test.cpp
  core/study/figures_test.cpp
  core/study/calibration_test.cpp
  core/study/comparisons_test.cpp
)
target_link_libraries(core_tests PRIVATE caldem_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE CALDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CALDEM_SCENARIOS="${CMAKE_SOURCE_DIR}/resources/scenarios" CALDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# ctest runs tests side by side: OpenMP threads must sleep, not spin, while
# they wait, or two tests on two cores slow each other down many times over.
set(CALDEM_TEST_ENV "OMP_WAIT_POLICY=PASSIVE")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ENVIRONMENT "${CALDEM_TEST_ENV}")

# End-to-end: the caldem program on scenario files.
add_test(NAME e2e.run_default COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_default
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/run_default.cmake)
set_tests_properties(e2e.run_default PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# caldem analyze on a run and on a directory of runs (docs/analysis.md).
add_test(NAME e2e.analyze_run COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_analyze
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/analyze_run.cmake)
set_tests_properties(e2e.analyze_run PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# compaction_ladder.yaml's figures with rows every 1000 and every 20 steps (issue 38).
add_test(NAME e2e.compaction_output_interval COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_compaction_interval
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/compaction_ladder.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/compaction_interval.cmake)
set_tests_properties(e2e.compaction_output_interval PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# A run stopped by a SimulationError: exit code 3, its outputs and the plots of its curves so far.
add_test(NAME e2e.run_failed COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_failed
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/default.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/run_failed.cmake)
set_tests_properties(e2e.run_failed PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# Regression: a short run reproduces its stored final state bit for bit on 1 and 2 threads.
add_test(NAME e2e.regression_hertz COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_regression -DCASE=regression_hertz
  -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/app/regression.cmake)
set_tests_properties(e2e.regression_hertz PROPERTIES LABELS "e2e" ENVIRONMENT "${CALDEM_TEST_ENV}")
add_test(NAME e2e.resume_bit_for_bit COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_resume -DCASE=regression_hertz
  -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/app/resume.cmake)
set_tests_properties(e2e.resume_bit_for_bit PROPERTIES LABELS "e2e" ENVIRONMENT "${CALDEM_TEST_ENV}")
# The decomposed run over MPI ranks (docs/parallel.md): the same bits as one
# process on 1, 2 and 3 ranks; what it cannot do refused before any step.
if(CALDEM_MPI)
  set(mpi_cases "settling\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_settling.yaml"
                "regression\;${CMAKE_CURRENT_SOURCE_DIR}/data/regression_hertz.yaml"
                "zones\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_zones.yaml"
                "eepa\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_eepa.yaml"
                "bonded\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_bonded.yaml"
                "compaction\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_compaction.yaml"
                "indentation\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_indentation.yaml"
                "roll\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_roll.yaml"
                "drift\;${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_drift.yaml")
  foreach(mpi_case ${mpi_cases})
    list(GET mpi_case 0 name)
    list(GET mpi_case 1 scenario)
    add_test(NAME mpi.same_bits_${name} COMMAND ${CMAKE_COMMAND}
      -DCALDEM=$<TARGET_FILE:caldem> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DSCENARIO=${scenario} -DNPS=1,2,3
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi_bits.cmake)
    set_tests_properties(mpi.same_bits_${name} PROPERTIES LABELS "mpi;e2e" TIMEOUT 600
      SKIP_REGULAR_EXPRESSION "SKIP: " ENVIRONMENT "${CALDEM_TEST_ENV}")
  endforeach()
  add_test(NAME mpi.resume_on_other_rank_counts COMMAND ${CMAKE_COMMAND}
    -DCALDEM=$<TARGET_FILE:caldem> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_bonded.yaml
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_resume -P ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi_resume.cmake)
  set_tests_properties(mpi.resume_on_other_rank_counts PROPERTIES LABELS "mpi;e2e" TIMEOUT 600
    SKIP_REGULAR_EXPRESSION "SKIP: " ENVIRONMENT "${CALDEM_TEST_ENV}")
  add_test(NAME mpi.cuts_follow_the_work COMMAND ${CMAKE_COMMAND}
    -DCALDEM=$<TARGET_FILE:caldem> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/mpi_drift.yaml -DMOST=1.3
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_balance -P ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi_balance.cmake)
  set_tests_properties(mpi.cuts_follow_the_work PROPERTIES LABELS "mpi;e2e" TIMEOUT 600
    SKIP_REGULAR_EXPRESSION "SKIP: " ENVIRONMENT "${CALDEM_TEST_ENV}")
  add_test(NAME mpi.refused COMMAND ${CMAKE_COMMAND}
    -DCALDEM=$<TARGET_FILE:caldem> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DSMALL_BOX=${CMAKE_CURRENT_SOURCE_DIR}/data/regression_hertz.yaml
    -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/nip_check_nip.yaml -DFEATURE=nip
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_refused -P ${CMAKE_CURRENT_SOURCE_DIR}/app/mpi_refused.cmake)
  set_tests_properties(mpi.refused PROPERTIES LABELS "mpi;e2e" TIMEOUT 600
    SKIP_REGULAR_EXPRESSION "SKIP: " ENVIRONMENT "${CALDEM_TEST_ENV}")
endif()
# docs/models.md is what `caldem help models` prints from the registries.
add_test(NAME docs.models_table COMMAND ${CMAKE_COMMAND} -DCALDEM=$<TARGET_FILE:caldem>
  -DDOC=${CMAKE_SOURCE_DIR}/docs/models.md -DOUT=${CMAKE_CURRENT_BINARY_DIR}/models_generated.md
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/models_doc.cmake)
set_tests_properties(docs.models_table PROPERTIES LABELS "unit")
# The program under hostile arguments and faults (issue 39): argument parsing,
# check refusing what run refuses, names that are paths, signals, a locked or
# unwritable output folder, a resumed process's curves.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# docs/validation.md quotes the committed `caldem validate --full` report: each
# "VALUE (full #N)" must be that report's caldem value of row N.
add_test(NAME docs.validation_cites_the_full_report COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/app/validation_citations.py ${CMAKE_SOURCE_DIR}/docs/validation.md
  ${CMAKE_SOURCE_DIR}/docs/validation_full/validation_report.md)
set_tests_properties(docs.validation_cites_the_full_report PROPERTIES LABELS "unit")
foreach(cli_case
    threads_not_a_number check_refuses_a_stiff_bond check_refuses_a_self_bond check_refuses_a_bond_across_100_cells
    check_refuses_an_empty_particle_list name_is_not_a_path sigint_finishes_the_step_and_writes_the_outputs
    sigterm_finishes_the_step_and_writes_the_outputs second_run_into_the_same_folder_is_refused
    unwritable_output_folder_is_found_before_stepping resumed_process_says_its_curves_cover_the_resumed_part)
  add_test(NAME e2e.hostile.${cli_case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/app/hostile_cli.py
    $<TARGET_FILE:caldem> ${CMAKE_CURRENT_BINARY_DIR}/hostile/${cli_case} ${cli_case})
  set_tests_properties(e2e.hostile.${cli_case} PROPERTIES LABELS "e2e" TIMEOUT 300 ENVIRONMENT "${CALDEM_TEST_ENV}")
endforeach()
# The fuzz corpus (tests/fuzz/fuzz_scenarios.py): a fixed-seed set of mutated
# scenarios through check and a short run; fails on any crash, hang, error
# without a location, false claim or file left by a refused input.
add_test(NAME fuzz.corpus COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_scenarios.py
  --caldem $<TARGET_FILE:caldem> --scenarios ${CMAKE_SOURCE_DIR}/resources/scenarios
  --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz --seed 39 --count 300 --jobs 2)
set_tests_properties(fuzz.corpus PROPERTIES LABELS "fuzz" TIMEOUT 1800 ENVIRONMENT "${CALDEM_TEST_ENV}")

# Every example scenario loads and validates (keys, units, ranges, models).
file(GLOB example_scenarios ${CMAKE_SOURCE_DIR}/resources/scenarios/*.yaml)
# The scenarios of docs/validation.md's readings and calibration starts load too
# (comparisons.yaml is the validate table, not a scenario).
file(GLOB validation_scenarios ${CMAKE_SOURCE_DIR}/resources/validation/*.yaml)
list(FILTER validation_scenarios EXCLUDE REGEX "comparisons\\.yaml$")
add_test(NAME e2e.examples_check COMMAND caldem check ${example_scenarios} ${validation_scenarios})
set_tests_properties(e2e.examples_check PROPERTIES LABELS "unit" ENVIRONMENT "${CALDEM_TEST_ENV}")
# A 20 m/s glass impact at the default step: `caldem check` warns and names the key (issue 38).
add_test(NAME e2e.check_warns_of_a_coarse_step COMMAND caldem check ${CMAKE_CURRENT_SOURCE_DIR}/data/glass_impact.yaml)
set_tests_properties(e2e.check_warns_of_a_coarse_step PROPERTIES LABELS "unit"
  PASS_REGULAR_EXPRESSION "warning: a Hertz contact of glass .* at 20 m/s.* 18\\.[0-9] steps .*lower time_step\\.rayleigh_fraction to 0\\.12")
# `caldem run` of a nip prints its thickness after calendering (issue 32: the
# run's answer on the terminal, not only in summary.json).
add_test(NAME e2e.run_nip_prints_the_thickness_after_calendering COMMAND caldem run
  ${CMAKE_CURRENT_SOURCE_DIR}/data/nip_monolayer.yaml --threads 1 --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_nip_monolayer)
set_tests_properties(e2e.run_nip_prints_the_thickness_after_calendering PROPERTIES LABELS "e2e"
  PASS_REGULAR_EXPRESSION "thickness_after_calendering: [0-9]+\\.[0-9][0-9] um" ENVIRONMENT "${CALDEM_TEST_ENV}")
# The gimenez2018 C1 electrode from its recipe (docs/validation.md, "Electrode generation").
add_test(NAME e2e.generate_gimenez2018_c1 COMMAND caldem generate
  ${CMAKE_SOURCE_DIR}/resources/scenarios/gimenez2018_c1.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_generate_c1)
set_tests_properties(e2e.generate_gimenez2018_c1 PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")

# `caldem generate` then `caldem run` keeps the bonds (issue 38).
add_test(NAME e2e.generate_then_run_keeps_bonds COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_generate_run
  -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/generate_bonded.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/app/generate_run.cmake)
set_tests_properties(e2e.generate_then_run_keeps_bonds PROPERTIES LABELS "e2e" ENVIRONMENT "${CALDEM_TEST_ENV}")
# `caldem analyze` of a generate folder and of a saved state (issue 38).
add_test(NAME e2e.analyze_generated_and_states COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_analyze_generated
  -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/generate_bonded.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/app/analyze_generated.cmake)
set_tests_properties(e2e.analyze_generated_and_states PROPERTIES LABELS "e2e" ENVIRONMENT "${CALDEM_TEST_ENV}")
# Studies (docs/calibration.md): a sweep of compaction_ladder.yaml whose variants rerun alone to the
# same bits; a calibration that recovers the parameters of a synthetic target; bad input to both.
add_test(NAME e2e.sweep_ladder COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_sweep
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/compaction_ladder.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/sweep_ladder.cmake)
set_tests_properties(e2e.sweep_ladder PROPERTIES LABELS "e2e;slow" TIMEOUT 3600 ENVIRONMENT "${CALDEM_TEST_ENV}")
add_test(NAME e2e.calibrate_synthetic COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_calibrate
  -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/app/calibrate_synthetic.cmake)
set_tests_properties(e2e.calibrate_synthetic PROPERTIES LABELS "e2e;slow" TIMEOUT 900 ENVIRONMENT "${CALDEM_TEST_ENV}")
add_test(NAME e2e.study_bad_input COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_study_bad
  -DSCENARIOS=${CMAKE_SOURCE_DIR}/resources/scenarios -P ${CMAKE_CURRENT_SOURCE_DIR}/app/study_bad_input.cmake)
set_tests_properties(e2e.study_bad_input PROPERTIES LABELS "e2e" ENVIRONMENT "${CALDEM_TEST_ENV}")
# caldem validate --quick: the whole table's --quick rows (about 15 minutes on 2 idle cores; its report
# as of the last run is docs/validation_quick/validation_report.md).
add_test(NAME e2e.validate_quick COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_validate
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/validate_quick.cmake)
set_tests_properties(e2e.validate_quick PROPERTIES LABELS "e2e;slow" TIMEOUT 5400 ENVIRONMENT "${CALDEM_TEST_ENV}")

# Scenes: pictures rendered offscreen through OSMesa with DISPLAY unset,
# linked like the headless program (app/CMakeLists.txt).
add_executable(scenes_tests
  scenes/scenes_test_main.cpp
  scenes/scene_fixture.cpp
  scenes/periodic_segment_test.cpp
  scenes/force_chains_test.cpp
  scenes/offscreen_shim_test.cpp
  scenes/scene_render_test.cpp
  scenes/tools_layer_test.cpp
  scenes/plots_export_test.cpp
  scenes/render_spec_test.cpp
  scenes/picture_reference_test.cpp
  scenes/png_file_test.cpp
  scenes/fxaa_pass_test.cpp
  scenes/bench_lattice.cpp
)
caldem_link_offscreen(scenes_tests)
target_link_libraries(scenes_tests PRIVATE GTest::gtest)
target_compile_definitions(scenes_tests PRIVATE CALDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(scenes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
gtest_discover_tests(scenes_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ENVIRONMENT "${CALDEM_TEST_ENV}")
add_test(NAME e2e.run_snapshots COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_snapshots
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/compaction_snapshots.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/scenes/run_snapshots.cmake)
set_tests_properties(e2e.run_snapshots PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# Movies of the default run through ffmpeg, from snapshots and from saved states (issue 38).
add_test(NAME e2e.movie_of_the_default_run COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_movie
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/default.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/app/movie.cmake)
set_tests_properties(e2e.movie_of_the_default_run PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# The snapshot benchmark (docs/rendering.md); built on request, not a test.
add_executable(scenes_render_benchmark EXCLUDE_FROM_ALL scenes/render_benchmark.cpp scenes/bench_lattice.cpp)
caldem_link_offscreen(scenes_render_benchmark)
target_include_directories(scenes_render_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

# GUI: the Qt 6 main window under an Xvfb server that the test command starts
# itself (widgets/xvfb_run.sh), so the tests run without a display.
if(TARGET caldem_widgets)
  # One executable per test file, each case registered by name (one Xvfb server per case).
  function(caldem_gui_tests target source)
    add_executable(${target} ${source})
    set_target_properties(${target} PROPERTIES AUTOMOC ON)
    target_link_libraries(${target} PRIVATE caldem_widgets Qt6::Test)
    vtk_module_autoinit(TARGETS ${target} MODULES ${VTK_LIBRARIES})
    foreach(gui_case ${ARGN})
      add_test(NAME gui.${gui_case}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/widgets/xvfb_run.sh $<TARGET_FILE:${target}> ${gui_case})
      set_tests_properties(gui.${gui_case} PROPERTIES LABELS "gui" TIMEOUT 180
        ENVIRONMENT "${CALDEM_TEST_ENV};QT_QPA_PLATFORM=xcb")
    endforeach()
  endfunction()
  caldem_gui_tests(widgets_tests widgets/gui_test.cpp
      ContactEditSavesExactlyThatKey OpenedAndSavedUnchangedIsTheSameScenario BadValueShowsItsValidationMessage
      RunPauseAndStepCountStepsAndPlot ViewRendersANonBlankFrame MalformedFileShowsTheLoaderMessageAndChangesNothing
      ParameterChangedWhileRunningReachesTheEngineAndIsMarked RunToTheEndWritesTheFilesOfCaldemRun
      RecipeImpliesAParticleCountAsTheUserTypes ProcessEditorIsBuiltFromStageDescriptions
      ProcessPlotShowsThePunchForAnIndentation
      EveryValueOfTheExamplesIsEditedInPlace EveryEntryOfTheExamplesIsRemovedInPlace
      ProcessParameterEditChangesOnlyThatValueInTheFile BadProcessValueShowsItsMessageAndWritesNothing
      CompactionStagesAreATableOfKindAndValue ChoosingAProcessWritesItsSectionAndNoneTakesItOut
      GenerateCanBeCancelledAndLeavesTheScenarioAsItWas GenerateOnASmallRecipeSetsTheParticleCount
      ContactPresetFillsTheModelAndItsParameters BondReadingIsChosenAndWrittenIntoTheFile
      ContactPairsAreAddedAndRemovedInTheFile
      PhasesAreAddedAndRemovedInTheFile IntegerFieldsAcceptWholeNumbersOnly RunWithARenderSectionWritesItsPictures
      OpenStateContinuesTheSavedRunBitForBit)
  # The GUI as a new user meets it (issue 36).
  caldem_gui_tests(widgets_user_tests widgets/gui_user_test.cpp
      SaveWithValuesNotValidIsRefusedAndNamesThem RunStepAndResetWithAValueNotValidAreRefused
      OpenStateFindsTheScenarioOfARelativePath OpenStateRunsAsResumeDoesAndResetGoesBackToTheStart
      EditorsFitTheirPanelAtTheDefaultAndASmallSize GenerateOffersTheBondLawTheRecipesBondsNeed
      OpeningAnotherScenarioShowsItsOwnViewStatusAndPlots MessagesGiveTheFieldsUnitAndMoveNoField
      OutputFolderIsAbsoluteAndSaveAsStartsOutsideTheExamples MaterialsAreEditedInPlaceAndCheckedByTheirRows
      StatusGivesTheTimeLeftAndTheOutputTabTheStateInterval UndoRedoAndTheKeysOfADesktopProgram
      PlotReadoutGivesTheForceAndPorosityAtTheCursor ExportWritesAPictureOfTheChosenSizeAndThePlots)
  # Gravity and rigid walls in the Process tab (issue 38).
  caldem_gui_tests(widgets_body_tests widgets/gui_body_test.cpp
      GravityTypedIsWrittenAsThatKeyAlone GravityOfTheWrongDimensionIsRefusedWithTheLoadersMessage
      RigidTickedWritesItAndUntickedTakesItOut AFileWithGravityAndRigidShowsThem
      RunWithGravityGivesTheParticlesOfCaldemRun)
  # Reset after Generate and the edits made since; Reset or Open right after Run.
  caldem_gui_tests(widgets_reset_tests widgets/gui_reset_test.cpp
      ResetAfterGenerateTakesTheRunStepsTypedSince ResetAfterGenerateRunsTheContactLawEditedSince
      ResetAfterARecipeEditSaysTheStructureIsFromBeforeIt ResetOrOpenRightAfterRunStopsThatRun)
  # The sweep dialog (widgets/sweep_dialog.h) and its wiring into the main window.
  caldem_gui_tests(sweep_dialog_tests widgets/sweep_dialog_test.cpp
      ListsTheVariantsAndOpensOneWithItsRun AFolderThatIsNotASweepIsRefusedWithItsReason)
endif()

# The live 3-D view under Xvfb: zoom, force chains, picking (issue 36).
if(TARGET caldem_widgets)
  add_executable(view_tests widgets/view_test.cpp scenes/bench_lattice.cpp)
  set_target_properties(view_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(view_tests PRIVATE caldem_widgets Qt6::Test)
  vtk_module_autoinit(TARGETS view_tests MODULES ${VTK_LIBRARIES})
  foreach(view_case ZoomWorksInTheParallelCameras ForceChainsAreTheClearestThingWhenOn ClickReadsTheParticleUnderTheCursor
      RateReadoutShowsTheFramesPerSecondTheViewDraws)
    add_test(NAME gui.view.${view_case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/widgets/xvfb_run.sh $<TARGET_FILE:view_tests> ${view_case})
    set_tests_properties(gui.view.${view_case} PROPERTIES LABELS "gui" TIMEOUT 180
      ENVIRONMENT "${CALDEM_TEST_ENV};QT_QPA_PLATFORM=xcb")
  endforeach()
endif()

# The live view's cost per frame under Xvfb (docs/rendering.md); built on request, not a test.
if(TARGET caldem_widgets)
  add_executable(view_benchmark EXCLUDE_FROM_ALL widgets/view_benchmark.cpp scenes/bench_lattice.cpp)
  target_link_libraries(view_benchmark PRIVATE caldem_widgets Qt6::Test)
  vtk_module_autoinit(TARGETS view_benchmark MODULES ${VTK_LIBRARIES})
endif()
