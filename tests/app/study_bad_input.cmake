# Bad input to caldem sweep and caldem calibrate: an unknown key, a value of
# the wrong unit, an empty range, a target file with missing columns. Each is
# a clear error naming the argument, exit code 2, and nothing is run or
# written (the --out folder is not even made).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/no_value.csv "figure,target\nspringback [%],6\n")
file(WRITE ${OUT}/no_curve.csv "depth [m],force [N]\n1e-6,1e-3\n")
file(WRITE ${OUT}/good.csv "figure,value\nspringback [%],6\n")
set(ladder ${SCENARIOS}/compaction_ladder.yaml)
# Each case: the command and its arguments separated by '^', then '|' and
# what its error must say (a regular expression).
set(cases
  "sweep^--set^materials.am.youngs_modulu=1 GPa|--set materials.am.youngs_modulu=1 GPa: variant v001.*unknown key 'youngs_modulu'"
  "sweep^--set^materials.am.youngs_modulus=1 GPa,2 um|--set materials.am.youngs_modulus=1 GPa,2 um: variant v002.*compaction_ladder.yaml:12:21: materials.am.youngs_modulus: '2 um' has units of m"
  "sweep^--set^materials.am.youngs_modulus=|--set materials.am.youngs_modulus=: an empty list of values"
  "sweep^--set^contacts[7].friction=0.1|--set contacts\\[7\\].friction=0.1: contacts has 2 items"
  "calibrate^--target^${OUT}/no_value.csv^--free^contacts[0].friction=[0.1,0.5]|--target ${OUT}/no_value.csv: a table of target figures needs the columns 'figure' and 'value'"
  "calibrate^--target^${OUT}/no_curve.csv^--free^contacts[0].friction=[0.1,0.5]|--target ${OUT}/no_curve.csv: the columns 'depth \\[m\\]' and 'force \\[N\\]' are not both columns"
  "calibrate^--target^${OUT}/good.csv^--free^contacts[0].friction=[0.5,0.1]|--free contacts\\[0\\].friction=\\[0.5,0.1\\]: an empty range"
  "calibrate^--target^${OUT}/good.csv^--free^materials.am.youngs_modulus=[1 um,2 um]|--free materials.am.youngs_modulus=\\[1 um,2 um\\]: the scenario's value '1 GPa' has units of"
  "calibrate^--target^${OUT}/good.csv^--free^materials.am.youngs_modulu=[1 GPa,2 GPa]|variant lower bounds.*unknown key 'youngs_modulu'")
foreach(c IN LISTS cases)
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} call)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${c}" ${after} -1 expected)
  string(REPLACE "^" ";" argv "${call}")
  list(POP_FRONT argv command)
  execute_process(COMMAND ${CALDEM} ${command} ${ladder} ${argv} --out ${OUT}/must_not_exist
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "caldem ${call}: exit code ${rc}, not 2: ${out} ${err}")
  endif()
  if(NOT err MATCHES "${expected}")
    message(FATAL_ERROR "caldem ${call}: the error does not say '${expected}':\n${err}")
  endif()
  if(NOT err MATCHES "nothing was run")
    message(FATAL_ERROR "caldem ${call}: the error does not say that nothing was run:\n${err}")
  endif()
  if(EXISTS ${OUT}/must_not_exist)
    message(FATAL_ERROR "caldem ${call} wrote ${OUT}/must_not_exist")
  endif()
endforeach()
