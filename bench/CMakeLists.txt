# Benchmarks, each side by side with its baseline in the same run.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE crashlab::sim PkgConfig::BULLET benchmark::benchmark crashlab_build_flags)
add_executable(track_bench track_bench.cc)
target_link_libraries(track_bench PRIVATE crashlab::video crashlab::sim opencv_core opencv_videoio benchmark::benchmark crashlab_build_flags)
# Whole-process start-up of both executables (run from the project root).
add_executable(startup_bench startup_bench.cc)
target_link_libraries(startup_bench PRIVATE benchmark::benchmark crashlab_build_flags)
target_include_directories(startup_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(startup_bench crashlab crashlab-video)
# Monte Carlo of the impact's error bars (coverage of the 95 % intervals).
add_executable(impact_coverage impact_coverage.cc)
target_link_libraries(impact_coverage PRIVATE crashlab::estimation crashlab::sim Threads::Threads crashlab_build_flags)
# Its small version in the suite: eight crashes (four passive, four driven),
# the pooled coverage of their 56 intervals at least 0.7 (measured 0.82; the
# intervals of one crash miss together, so eight crashes scatter widely). The
# window averages it replaced covered 0.77 of Δv and 0.35 of restitutions.
if(CRASHLAB_BUILD_TESTS)
  add_test(NAME ImpactCoverageSmall COMMAND impact_coverage --crashes 8 --jobs 2 --min-coverage 0.7)
  set_tests_properties(ImpactCoverageSmall PROPERTIES TIMEOUT 600)
endif()
# Real footage against Tracker's hand marks (datasets/real): RMSE,
# swaps and untracked marks per clip, printed; exit 1 past a limit.
add_executable(real_footage real_footage.cc)
target_link_libraries(real_footage PRIVATE crashlab::pipeline_video opencv_core opencv_imgcodecs opencv_videoio opencv_tracking crashlab_build_flags)
if(CRASHLAB_BUILD_TESTS)
  # In the suite on the four bundled clips, every way (as written, renamed,
  # sizes 15 % off, a wrong colour): the table is in the log.
  add_test(NAME RealFootage COMMAND real_footage --min-clips 4
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(RealFootage PROPERTIES TIMEOUT 600)
endif()
# Simulation in the loop on the demo clip: as it was, serial, and the default.
add_executable(sim_fit_bench sim_fit_bench.cc)
target_link_libraries(sim_fit_bench PRIVATE crashlab::pipeline_video crashlab_build_flags)
# Identifying the robot's program on rendered footage (confusion matrix,
# custom gains) and the designed experiment against random lamps.
add_executable(identify_bench identify_bench.cc)
target_link_libraries(identify_bench PRIVATE crashlab::pipeline_video crashlab::sim crashlab_build_flags)
if(CRASHLAB_BUILD_TESTS)
  # Its small version in the suite: each named controller once (6 s clips),
  # all ranked right; four design trials, the designed lamp no slower.
  add_test(NAME IdentifyRenderedSmall
           COMMAND identify_bench --seeds 1 --lamps 1 --duration 6 --custom 0 --trials 4 --min-correct 1
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(IdentifyRenderedSmall PROPERTIES TIMEOUT 900)
endif()
