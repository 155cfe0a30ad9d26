add_executable(crashlab
  main.cc
  simulate_command.cc
)
target_link_libraries(crashlab PRIVATE
  crashlab::core crashlab::sim
  CLI11::CLI11 crashlab_build_flags)
set_target_properties(crashlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
