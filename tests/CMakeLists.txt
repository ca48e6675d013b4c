find_package(GTest REQUIRED)
include(GoogleTest)

# Fast unit and physics tests of the core.
add_executable(core_tests
  core/bond/parallel_bond_test.cpp
  core/contact/eepa_test.cpp
  core/contact/hertz_impact_test.cpp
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
  core/math/flags_test.cpp
  core/model/state_test.cpp
  core/io/units_test.cpp
  core/process/process_test.cpp
  core/process/nip_test.cpp
  core/process/process_registry_test.cpp
  core/io/scenario_errors_test.cpp
  core/analysis/porosity_test.cpp
  core/analysis/thickness_test.cpp
  core/analysis/microstructure_test.cpp
  core/analysis/tortuosity_test.cpp
  core/io/state_file_test.cpp
  core/generate/bonds_test.cpp
  core/generate/generation_test.cpp
  core/generate/size_distribution_test.cpp
)
target_link_libraries(core_tests PRIVATE caldem_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE CALDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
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
# Every example scenario loads and validates (keys, units, ranges, models).
file(GLOB example_scenarios ${CMAKE_SOURCE_DIR}/resources/scenarios/*.yaml)
add_test(NAME e2e.examples_check COMMAND caldem check ${example_scenarios})
set_tests_properties(e2e.examples_check PROPERTIES LABELS "unit" ENVIRONMENT "${CALDEM_TEST_ENV}")
# The gimenez2018 C1 electrode from its recipe (docs/validation.md, "Electrode generation").
add_test(NAME e2e.generate_gimenez2018_c1 COMMAND caldem generate
  ${CMAKE_SOURCE_DIR}/resources/scenarios/gimenez2018_c1.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/e2e_generate_c1)
set_tests_properties(e2e.generate_gimenez2018_c1 PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")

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
)
caldem_link_offscreen(scenes_tests)
target_link_libraries(scenes_tests PRIVATE GTest::gtest)
target_include_directories(scenes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
gtest_discover_tests(scenes_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ENVIRONMENT "${CALDEM_TEST_ENV}")
add_test(NAME e2e.run_snapshots COMMAND ${CMAKE_COMMAND}
  -DCALDEM=$<TARGET_FILE:caldem> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/e2e_snapshots
  -DSCENARIO=${CMAKE_SOURCE_DIR}/resources/scenarios/compaction_snapshots.yaml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/scenes/run_snapshots.cmake)
set_tests_properties(e2e.run_snapshots PROPERTIES LABELS "e2e;slow" ENVIRONMENT "${CALDEM_TEST_ENV}")
# The snapshot benchmark (docs/performance.md); built on request, not a test.
add_executable(scenes_render_benchmark EXCLUDE_FROM_ALL scenes/render_benchmark.cpp scenes/scene_fixture.cpp)
caldem_link_offscreen(scenes_render_benchmark)
target_include_directories(scenes_render_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)

# GUI: the Qt 6 main window under an Xvfb server that the test command starts
# itself (widgets/xvfb_run.sh), so the tests run without a display.
if(TARGET caldem_widgets)
  add_executable(widgets_tests widgets/gui_test.cpp)
  set_target_properties(widgets_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(widgets_tests PRIVATE caldem_widgets Qt6::Test)
  vtk_module_autoinit(TARGETS widgets_tests MODULES ${VTK_LIBRARIES})
  foreach(gui_case
      ContactEditSavesExactlyThatKey OpenedAndSavedUnchangedIsTheSameScenario BadValueShowsItsValidationMessage
      RunPauseAndStepCountStepsAndPlot ViewRendersANonBlankFrame MalformedFileShowsTheLoaderMessageAndChangesNothing
      ParameterChangedWhileRunningReachesTheEngineAndIsMarked RunToTheEndWritesTheFilesOfCaldemRun
      RecipeImpliesAParticleCountAsTheUserTypes ProcessEditorIsBuiltFromStageDescriptions
      ProcessPlotShowsThePunchForAnIndentation
      EveryValueOfTheExamplesIsEditedInPlace EveryEntryOfTheExamplesIsRemovedInPlace
      ProcessParameterEditChangesOnlyThatValueInTheFile BadProcessValueShowsItsMessageAndWritesNothing
      CompactionStagesAreATableOfKindAndValue ChoosingAProcessWritesItsSectionAndNoneTakesItOut
      GenerateCanBeCancelledAndLeavesTheScenarioAsItWas GenerateOnASmallRecipeSetsTheParticleCount
      ContactPresetFillsTheModelAndItsParameters ContactPairsAreAddedAndRemovedInTheFile
      PhasesAreAddedAndRemovedInTheFile IntegerFieldsAcceptWholeNumbersOnly RunWithARenderSectionWritesItsPictures
      OpenStateContinuesTheSavedRunBitForBit)
    add_test(NAME gui.${gui_case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/widgets/xvfb_run.sh $<TARGET_FILE:widgets_tests> ${gui_case})
    set_tests_properties(gui.${gui_case} PROPERTIES LABELS "gui" TIMEOUT 180
      ENVIRONMENT "${CALDEM_TEST_ENV};QT_QPA_PLATFORM=xcb")
  endforeach()
endif()
