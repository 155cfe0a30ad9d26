# Benchmarks, each side by side with its baseline in the same run.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE crashlab::sim PkgConfig::BULLET benchmark::benchmark crashlab_build_flags)
add_executable(track_bench track_bench.cc)
target_link_libraries(track_bench PRIVATE crashlab::pipeline_video crashlab::sim opencv_core opencv_videoio benchmark::benchmark crashlab_build_flags)
# Whole-process start-up of both executables (run from the project root).
add_executable(startup_bench startup_bench.cc)
target_link_libraries(startup_bench PRIVATE benchmark::benchmark crashlab_build_flags)
target_include_directories(startup_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(startup_bench crashlab crashlab-video)
# Monte Carlo of the impact's error bars (coverage of the 95 % intervals).
add_executable(impact_coverage impact_coverage.cc)
target_link_libraries(impact_coverage PRIVATE crashlab::estimation crashlab::sim Threads::Threads crashlab_build_flags)
# Its small version in the suite: 60 crashes (30 passive, 30 driven), 420
# intervals, 2.6 min on 2 cores (3.7 under ctest on a shared machine). The
# pooled coverage must lie in a two-sided band, 0.88-0.99: too narrow
# intervals fail, and so do too wide ones. The intervals of one crash miss together: the misses per crash
# scatter 2.15 times a binomial's (measured, printed by the run), so the 420
# count as about 195 independent ones. Binomial at n = 195: an honest
# estimator (true coverage 0.95) fails 0.06 % of the time (0.94: 0.08 %,
# 0.93: 0.5 %, 0.97: 1.9 %); sigmas half the truth (Gaussian coverage 0.67;
# 0.80 even with heavy tails) pass with probability below 2e-3, and three
# times the truth (coverage 1 - 4e-9 for Gaussian errors) needs 5 misses of
# 420 to pass: at the rate its run shows (1 of 420, a PDOF's heavy tail)
# that happens with probability 0.4 % (5 % were it 2 of 420).
# `--sigma-scale 0.5` / `3` (a test of the test: every interval scaled about
# its value) must make it fail; docs/reconstruction.md has those runs. The
# window averages it replaced covered 0.77 of Δv and 0.35 of restitutions.
if(CRASHLAB_BUILD_TESTS)
  add_test(NAME ImpactCoverageSmall
           COMMAND impact_coverage --crashes 60 --jobs 2 --min-coverage 0.88 --max-coverage 0.99)
  set_tests_properties(ImpactCoverageSmall PROPERTIES TIMEOUT 600)
endif()
# Real footage against Tracker's hand marks (datasets/real): RMSE,
# swaps and untracked marks per clip, printed; exit 1 past a limit.
add_executable(real_footage real_footage.cc footage_score.cc clip_frames.cc)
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
# crashlab batch on 1 job and on 2, whole processes, interleaved: both times,
# the ratio and whether the outputs are the same bytes (run from the root).
add_executable(batch_bench batch_bench.cc)
target_link_libraries(batch_bench PRIVATE crashlab_build_flags)
add_dependencies(batch_bench crashlab crashlab-video)
# Fits without a collision against the Cramer-Rao bound of a straight line
# (issue #24 item 4): start speed and heading, the models chosen, coverage.
add_executable(no_collision_crb no_collision_crb.cc)
target_link_libraries(no_collision_crb PRIVATE crashlab::estimation Eigen3::Eigen crashlab_build_flags)
if(CRASHLAB_BUILD_TESTS)
  # Its small version in the suite: 1500 trials (3000 fits, ~3 s). The ratio
  # (RMS of error / bound) must be at most 1.1 in speed and heading. Seeds
  # 1-12 give 0.98-1.06 (the highest where one false acceleration gets
  # through); BIC alone gives ~1.45 and fails.
  add_test(NAME NoCollisionCramerRaoSmall COMMAND no_collision_crb --trials 1500 --max-ratio 1.1)
  set_tests_properties(NoCollisionCramerRaoSmall PROPERTIES TIMEOUT 300)
  # A test of the test: with BIC alone choosing the model it must fail.
  add_test(NAME NoCollisionCramerRaoSmallFailsBicAlone
           COMMAND no_collision_crb --trials 1500 --max-ratio 1.1 --acceleration-false-alarm 1)
  set_tests_properties(NoCollisionCramerRaoSmallFailsBicAlone PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "FAIL: speed ratio [0-9.]+ above 1.100")
endif()
# Stress clips made from a real one (an edge cut, 240x180 JPEG at 15 fps, a
# hand over a puck, a puck of another look) against its hand marks; exit 1
# past a limit.
add_executable(stress_footage stress_footage.cc footage_score.cc clip_frames.cc)
target_link_libraries(stress_footage PRIVATE crashlab::pipeline_video opencv_core opencv_imgcodecs opencv_imgproc opencv_videoio crashlab_build_flags)
if(CRASHLAB_BUILD_TESTS)
  add_test(NAME StressFootage COMMAND stress_footage WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(StressFootage PROPERTIES TIMEOUT 600)
endif()
