# Benchmarks, each side by side with its baseline in the same run.
add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE crashlab::sim PkgConfig::BULLET benchmark::benchmark crashlab_build_flags)
