# The install as someone else's project sees it (ctest: InstallConsumer):
# cmake --install into a fresh prefix, the consumer project (consumer/)
# configured with find_package(crashlab) against it, built and run on a
# bundled scenario; its trajectory.csv must be the bytes the installed
# `crashlab simulate` writes, its reconstruction must find the simulated
# impact, and its pixel must be the default camera's closed form.
#
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... -DSCENARIO=... -P install_test.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/consumer-out)
set(prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/crashlab/core/scenario.h include/crashlab/pipeline/simulate.h
          lib/cmake/crashlab/crashlabConfig.cmake lib/libcrashlab_sim.a bin/crashlab)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# No internal header is installed (they carry Ceres, OpenCV or the stages' insides).
foreach(f estimation/ceres_setup.h video/tracker_internal.h pipeline/homework_internal.h)
  if(EXISTS ${prefix}/include/crashlab/${f})
    message(FATAL_ERROR "the install holds the internal header ${f}")
  endif()
endforeach()
message(STATUS "installed into ${prefix}")

set(launcher "")
find_program(CCACHE ccache)
if(CCACHE)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK}/build -j2)
run(${WORK}/build/consumer ${SCENARIO} ${WORK}/consumer-out)
set(output "${run_out}")
message(STATUS "the consumer printed:\n${output}")

run(${prefix}/bin/crashlab simulate ${SCENARIO} --out ${WORK}/cli-out --quiet)
run(${CMAKE_COMMAND} -E compare_files ${WORK}/consumer-out/trajectory.csv
    ${WORK}/cli-out/trajectory.csv)
message(STATUS "its trajectory.csv is the bytes of the installed crashlab simulate's")

set(number "(-?[0-9.]+)")
if(NOT output MATCHES "simulated: impact at t = ${number} s, delta-v [^ ]+ ${number} m/s")
  message(FATAL_ERROR "no simulated impact in the consumer's output")
endif()
set(sim_t ${CMAKE_MATCH_1})
set(sim_dv ${CMAKE_MATCH_2})
if(NOT output MATCHES "reconstructed: impact at t = ${number} s, delta-v [^ ]+ ${number} \\+- ${number} m/s")
  message(FATAL_ERROR "no reconstructed impact in the consumer's output")
endif()
set(rec_t ${CMAKE_MATCH_1})
set(rec_dv ${CMAKE_MATCH_2})
set(rec_sigma ${CMAKE_MATCH_3})
# Within 20 ms of the simulated impact, and a delta-v between half the
# simulated and all of it: the fit windows' average, which falls short of the
# collision pulse because the robots push on after it (docs/reconstruction.md).
function(thousandths var text)  # "-1.234" -> -1234 (the consumer prints 3 decimals)
  string(REPLACE "." "" digits "${text}")
  math(EXPR value "${digits}")
  set(${var} ${value} PARENT_SCOPE)
endfunction()
foreach(v sim_t sim_dv rec_t rec_dv)
  thousandths(${v} ${${v}})
endforeach()
math(EXPR dt "${rec_t} - ${sim_t}")
math(EXPR dv_half "${sim_dv} / 2")
if(dt GREATER 20 OR dt LESS -20 OR rec_dv GREATER sim_dv OR rec_dv LESS dv_half)
  message(FATAL_ERROR "the reconstruction is off: impact ${dt} ms from the simulated, delta-v "
                      "${rec_dv} mm/s against ${sim_dv} mm/s simulated")
endif()
message(STATUS "its reconstruction: impact ${dt} ms from the simulated, delta-v ${rec_dv} "
               "of ${sim_dv} mm/s")

# The default camera looks straight down from 1 m: u = 319.5 + 500 x, v = 239.5 - 500 y.
if(NOT output MATCHES "impact point \\(${number}, ${number}\\) m is pixel \\(${number}, ${number}\\)")
  message(FATAL_ERROR "no impact pixel in the consumer's output")
endif()
thousandths(x ${CMAKE_MATCH_1})
thousandths(y ${CMAKE_MATCH_2})
string(REPLACE "." "" u_tenths ${CMAKE_MATCH_3})
string(REPLACE "." "" v_tenths ${CMAKE_MATCH_4})
math(EXPR du "${u_tenths} - (3195 + 5 * ${x})")
math(EXPR dv "${v_tenths} - (2395 - 5 * ${y})")
if(du GREATER 5 OR du LESS -5 OR dv GREATER 5 OR dv LESS -5)
  message(FATAL_ERROR "the pixel is off the closed form by (${du}, ${dv}) tenths of a pixel")
endif()
message(STATUS "its pixel is the closed form's")
