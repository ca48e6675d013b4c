# End-to-end: a short compaction with snapshots under `caldem run` with no
# display; the PNGs exist, have the asked size and change over time; plots
# and ParaView files are written; `caldem render` draws the final state; and
# `caldem batch` runs a good and a bad scenario, reporting the bad one
# without stopping the good one.
unset(ENV{DISPLAY})
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(READ ${SCENARIO} text)
# Smaller and shorter than the example, with small pictures, for CI.
string(REPLACE "count: 1200" "count: 400" text "${text}")
string(REPLACE "box: {x: 120 um, y: 120 um}" "box: {x: 80 um, y: 80 um}" text "${text}")
string(REPLACE "steps: 4000}" "steps: 2000}" text "${text}")
string(REPLACE "snapshot_every: 1000" "snapshot_every: 1000" text "${text}")
string(REPLACE "size: [1200, 800]" "size: [480, 320]" text "${text}")
file(WRITE ${OUT}/small.yaml "${text}")

function(png_size file out_w out_h)
  file(READ ${file} header LIMIT 24 HEX)
  string(SUBSTRING "${header}" 0 16 magic)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${file} is not a PNG")
  endif()
  string(SUBSTRING "${header}" 32 8 w)
  string(SUBSTRING "${header}" 40 8 h)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  set(${out_w} ${w} PARENT_SCOPE)
  set(${out_h} ${h} PARENT_SCOPE)
endfunction()

execute_process(COMMAND ${CALDEM} run ${OUT}/small.yaml --out ${OUT}/run --threads 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem run failed (${rc}): ${err}")
endif()
foreach(view iso chains)
  foreach(i 0000 0001 0002)
    set(png ${OUT}/run/snapshots/${view}_${i}.png)
    if(NOT EXISTS ${png})
      message(FATAL_ERROR "missing ${png}; caldem said: ${out}")
    endif()
    png_size(${png} w h)
    if(NOT w EQUAL 480 OR NOT h EQUAL 320)
      message(FATAL_ERROR "${png} is ${w}x${h}, not 480x320")
    endif()
  endforeach()
  file(SHA256 ${OUT}/run/snapshots/${view}_0000.png first)
  file(SHA256 ${OUT}/run/snapshots/${view}_0002.png last)
  if(first STREQUAL last)
    message(FATAL_ERROR "the ${view} snapshots do not change over the run")
  endif()
  file(SIZE ${OUT}/run/snapshots/${view}_0002.png bytes)
  if(bytes LESS 5000)
    message(FATAL_ERROR "${view}_0002.png is ${bytes} bytes: a blank picture?")
  endif()
endforeach()
foreach(f plots/plate_force_z.png plots/kinetic_energy.png plots/contacts.png paraview/particles.pvd
          paraview/contacts.pvd paraview/particles_0000.vtp paraview/contacts_0001.vtp)
  if(NOT EXISTS ${OUT}/run/${f})
    message(FATAL_ERROR "missing ${f}")
  endif()
endforeach()

# The render: section's movie of each view: its 3 snapshots, playable to the end.
find_program(FFPROBE ffprobe REQUIRED)
foreach(view iso chains)
  set(movie ${OUT}/run/movies/${view}.mp4)
  execute_process(COMMAND ${FFPROBE} -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames
                  -of default=noprint_wrappers=1:nokey=1 ${movie} RESULT_VARIABLE rc OUTPUT_VARIABLE frames
                  ERROR_VARIABLE err)
  string(STRIP "${frames}" frames)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "" OR NOT frames EQUAL 3)
    message(FATAL_ERROR "movie ${movie}: ${frames} frames, ffprobe ${rc}: ${err}")
  endif()
endforeach()

execute_process(COMMAND ${CALDEM} render ${OUT}/run --view top --color-by coordination --size 300x200
                        --out ${OUT}/final_top.png RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "caldem render failed (${rc}): ${err}")
endif()
png_size(${OUT}/final_top.png w h)
if(NOT w EQUAL 300 OR NOT h EQUAL 200)
  message(FATAL_ERROR "caldem render wrote ${w}x${h}, not 300x200")
endif()

file(WRITE ${OUT}/bad.yaml "caldem: 1\nname: broken\nmaterials: {}\n")
string(REPLACE "name: compaction-snapshots" "name: batch-good" good "${text}")
string(REPLACE "snapshot_every: 1000" "snapshot_every: 0" good "${good}")
string(REGEX REPLACE "\n  movie: [^\n]*" "" good "${good}")  # no snapshots, no movie
file(WRITE ${OUT}/good.yaml "${good}")
# A small indentation beside them: its force-depth curve gets an overview too.
set(indentation ${CMAKE_CURRENT_LIST_DIR}/../data/mpi_indentation.yaml)
execute_process(COMMAND ${CALDEM} batch ${OUT}/bad.yaml ${OUT}/good.yaml ${indentation} --jobs 2 --out ${OUT}/batch
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "a batch with a bad scenario exited 0: ${out}")
endif()
if(NOT out MATCHES "bad: FAILED" OR NOT out MATCHES "batch-good: finished")
  message(FATAL_ERROR "unexpected batch progress lines: ${out} ${err}")
endif()
file(STRINGS ${OUT}/batch/batch_summary.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "batch_summary.csv has ${n} rows: ${rows}")
endif()
if(NOT EXISTS ${OUT}/batch/batch-good/summary.json OR NOT EXISTS ${OUT}/batch/plots/overview_plate_force_z.png
   OR NOT EXISTS ${OUT}/batch/plots/overview_indentation_force_depth.png)
  message(FATAL_ERROR "the good scenario of the batch has no outputs, no overview plot or no overview of its "
                      "process curve")
endif()
