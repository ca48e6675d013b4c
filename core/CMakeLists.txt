# caldem_core: the DEM engine. No Qt, no VTK: the layering is enforced here.
add_library(caldem_core STATIC
  contact/registry.cpp
  contact/restitution.cpp
  contact/eepa.cpp
  contact/hertz_mindlin.cpp
  engine/engine.cpp
  engine/bond_pass.cpp
  engine/diagnostics.cpp
  engine/heat.cpp
  engine/integrate.cpp
  engine/model.cpp
  engine/pair_pass.cpp
  engine/setup.cpp
  engine/surfaces.cpp
  engine/zones.cpp
  engine/time_step.cpp
  analysis/binder_phase.cpp
  analysis/contact_network.cpp
  analysis/coordination.cpp
  analysis/fabric.cpp
  analysis/fits.cpp
  analysis/overlaps.cpp
  analysis/force_chains.cpp
  analysis/stress.cpp
  analysis/tortuosity.cpp
  analysis/porosity.cpp
  analysis/sphere_pairs.cpp
  analysis/thickness.cpp
  generate/bonds.cpp
  generate/electrode_builder.cpp
  generate/growth_packing.cpp
  generate/particle_counts.cpp
  generate/random_insertion.cpp
  generate/size_distribution.cpp
  geometry/wall.cpp
  io/atomic_file.cpp
  io/csv.cpp
  io/electrode_loader.cpp
  io/limits.cpp
  io/particle_files.cpp
  io/process_loader.cpp
  io/render_spec_reader.cpp
  io/scenario_loader.cpp
  io/state_file.cpp
  io/units.cpp
  io/yaml_reader.cpp
  math/flags.cpp
  model/material.cpp
  model/render_spec.cpp
  model/scenario.cpp
  model/state.cpp
  neighbor/cell_grid.cpp
  neighbor/neighbor_list.cpp
  process/analysis.cpp
  process/nip.cpp
  process/process.cpp
  process/process_registry.cpp
  run/interrupt.cpp
  run/preflight.cpp
  run/prepare.cpp
  run/run_driver.cpp
  run/runner.cpp
  run/run_dir.cpp
  run/outputs.cpp
  parallel/launch.cpp
  study/calibration.cpp
  study/comparisons.cpp
  study/figures.cpp
  study/scenario_tree.cpp
  study/sweep.cpp
  study/text_table.cpp
)
target_include_directories(caldem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(caldem_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB ${CALDEM_NLOPT})
# The force loops vectorise across contacts (engine.cpp, pair_batch): sqrt and
# division need no errno and no trap, so they can run on all lanes and be
# blended. No -ffast-math and no FMA contraction: the results are the same
# IEEE operations in every lane, so a build for the local CPU
# (CALDEM_NATIVE) gives the same numbers as a generic x86-64 build.
target_compile_options(caldem_core PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(CALDEM_NATIVE)
  target_compile_options(caldem_core PRIVATE -march=native)
endif()
target_compile_definitions(caldem_core PUBLIC
  CALDEM_RESOURCE_DIR="${CMAKE_SOURCE_DIR}/resources"
  CALDEM_VERSION="${PROJECT_VERSION}")

# The built-in default scenario is compiled in, so `caldem run` works anywhere.
file(READ ${CMAKE_SOURCE_DIR}/resources/scenarios/default.yaml CALDEM_DEFAULT_SCENARIO)
configure_file(io/default_scenario.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/resources/scenarios/default.yaml)
target_sources(caldem_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp)

# The decomposed run over MPI ranks, in a library of its own so that the core
# does not depend on MPI; compiled with the core's floating-point options, as
# its arithmetic must give the core's bits.
if(CALDEM_MPI)
  add_library(caldem_parallel STATIC parallel/decomposed_run.cpp parallel/decomposed.cpp parallel/exchange.cpp
              parallel/pair_search.cpp parallel/force_passes.cpp parallel/surfaces.cpp parallel/states.cpp
              parallel/decomposed_bench.cpp)
  target_link_libraries(caldem_parallel PUBLIC caldem_core MPI::MPI_CXX)
  target_compile_options(caldem_parallel PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
  if(CALDEM_NATIVE)
    target_compile_options(caldem_parallel PRIVATE -march=native)
  endif()
  target_compile_definitions(caldem_core PUBLIC CALDEM_MPI)
endif()

# GCC 12 warns inside its own AVX-512 intrinsics when Eigen's dense kernels
# are inlined here (`__Y` "may be used uninitialized": the intrinsics'
# self-initialised placeholders, GCC bug 105593, fixed in GCC 13). The
# warning is about the compiler's header, not this code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(process/analysis.cpp analysis/tortuosity.cpp PROPERTIES COMPILE_OPTIONS
                              "-Wno-maybe-uninitialized")
endif()
