add_executable(crashlab
  main.cc
  simulate_command.cc
  render_command.cc
  calibrate_command.cc
  markers_command.cc
  track_command.cc
  momentum_command.cc
  fit_command.cc
  reconstruct_command.cc
  demo_command.cc
)
target_link_libraries(crashlab PRIVATE
  crashlab::core crashlab::sim crashlab::video crashlab::estimation
  CLI11::CLI11 crashlab_build_flags)
set_target_properties(crashlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
