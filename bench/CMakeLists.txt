# Benchmarks, each side by side with its baseline in the same run.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE crashlab::sim PkgConfig::BULLET benchmark::benchmark crashlab_build_flags)
add_executable(track_bench track_bench.cc)
target_link_libraries(track_bench PRIVATE crashlab::video crashlab::sim opencv_core opencv_videoio benchmark::benchmark crashlab_build_flags)
