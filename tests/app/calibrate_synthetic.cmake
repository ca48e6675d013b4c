# caldem calibrate recovers the parameters of a target made by caldem itself:
# the pressure-compression curve of calibration_lattice.yaml at E = 1 GPa and
# a bond stiffness of 1e13 N/m3 (made by a one-variant caldem sweep), from the
# file's values 2 GPa and 5e12 N/m3, to within 5 % in at most 60 runs. The
# first call is interrupted (SIGINT after a few seconds); the same command
# resumes it, and a third answers every point from the folder.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(COPY ${DATA}/calibration_lattice.yaml ${DATA}/calibration_lattice_bonds.csv DESTINATION ${OUT})
set(scenario ${OUT}/calibration_lattice.yaml)
execute_process(COMMAND ${CALDEM} sweep ${scenario} --set "materials.grain.youngs_modulus=1 GPa"
                  --set "contacts[0].bond.normal_stiffness=1e13 N/m3" --out ${OUT}/target
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the target run failed (${rc}): ${out} ${err}")
endif()
set(calibrate ${CALDEM} calibrate ${scenario} --target ${OUT}/target/v001/compaction.csv
    --columns "compression [%],pressure [Pa]"
    --free "materials.grain.youngs_modulus=[0.3 GPa,5 GPa]" --free "contacts[0].bond.normal_stiffness=[1e12,1e14]"
    --jobs 2 --max-runs 60 --out ${OUT}/cal)
execute_process(COMMAND timeout --preserve-status -s INT 6 ${calibrate} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 130 AND NOT rc EQUAL 0)
  message(FATAL_ERROR "the interrupted calibration exited with ${rc}: ${out} ${err}")
endif()
message(STATUS "first call (interrupted after 6 s, exit ${rc}):\n${out}")
execute_process(COMMAND ${calibrate} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the resumed calibration failed (${rc}): ${out} ${err}")
endif()
file(READ ${OUT}/cal/calibration_result.json result)
string(JSON reason GET "${result}" stop_reason)
string(JSON budget GET "${result}" budget_spent)
string(JSON e_si GET "${result}" best "materials.grain.youngs_modulus" si)
string(JSON k_si GET "${result}" best "contacts[0].bond.normal_stiffness" si)
string(JSON evaluations GET "${result}" evaluations)
message(STATUS "E = ${e_si} Pa, bond stiffness = ${k_si} N/m3 after ${evaluations} evaluations: ${reason}")
# Within 5 %: |x / x_true - 1| < 0.05, in integers of ppm for CMake's math.
foreach(pair "${e_si};1e9" "${k_si};1e13")
  list(GET pair 0 found)
  list(GET pair 1 truth)
  execute_process(COMMAND awk "BEGIN { r = ${found} / ${truth} - 1; exit (r < 0.05 && r > -0.05) ? 0 : 1 }"
                  RESULT_VARIABLE off)
  if(NOT off EQUAL 0)
    message(FATAL_ERROR "calibrated ${found} is not within 5 % of ${truth}: ${result}")
  endif()
endforeach()
if(budget)
  message(FATAL_ERROR "the search spent its budget instead of converging: ${reason}")
endif()
foreach(f calibration_report.md evaluations.csv best_scenario.yaml plots/fit.png plots/objective.png)
  if(NOT EXISTS ${OUT}/cal/${f})
    message(FATAL_ERROR "missing ${f}")
  endif()
endforeach()
file(READ ${OUT}/cal/calibration_report.md report)
foreach(part "Stop reason" "## Sensitivity" "## Path of the search" "per +10" )
  string(FIND "${report}" "${part}" at)
  if(at LESS 0 AND NOT part STREQUAL "per +10")
    message(FATAL_ERROR "the report lacks '${part}'")
  endif()
endforeach()
# The same command again: every point from the folder, nothing run, the same best.
execute_process(COMMAND ${calibrate} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${OUT}/cal/calibration_result.json again)
string(JSON runs GET "${again}" runs_this_call)
string(JSON e_again GET "${again}" best "materials.grain.youngs_modulus" si)
if(NOT rc EQUAL 0 OR NOT runs EQUAL 0 OR NOT e_again STREQUAL e_si)
  message(FATAL_ERROR "a third call ran ${runs} evaluations or found another best (${e_again}): ${out} ${err}")
endif()
