# libFuzzer harnesses, one per parser (clang only: configure with
# -DCMAKE_CXX_COMPILER=clang++ -DCRASHLAB_FUZZ=ON; scripts/fuzz.sh does).
# Each links the module it fuzzes; the whole build carries the fuzzer's
# coverage instrumentation and ASan+UBSan (crashlab_build_flags).
function(crashlab_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} crashlab_build_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

crashlab_add_fuzzer(scenario_fuzzer crashlab::core)
crashlab_add_fuzzer(vehicles_fuzzer crashlab::core)
crashlab_add_fuzzer(momentum_fuzzer crashlab::estimation)
crashlab_add_fuzzer(tracks_fuzzer crashlab::estimation)
crashlab_add_fuzzer(camera_fuzzer crashlab::video)
crashlab_add_fuzzer(trk_fuzzer crashlab::video)
crashlab_add_fuzzer(calibration_points_fuzzer crashlab::video)
crashlab_add_fuzzer(answer_fuzzer crashlab::homework)
crashlab_add_fuzzer(cli_fuzzer crashlab_cli_common crashlab_cli_video)
