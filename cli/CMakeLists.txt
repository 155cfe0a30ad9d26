# Three executables over the same commands (cli/commands.h): `crashlab` runs
# `simulate` and hands the others to `crashlab-fit` (fit, momentum) or
# `crashlab-video` (every command), each loading only what it needs.
add_library(crashlab_cli_common STATIC
  app.cc
  fit_command.cc
  momentum_command.cc
  print.cc
  print_simulation.cc
  simulate_command.cc
)
target_link_libraries(crashlab_cli_common
  PUBLIC crashlab::pipeline CLI11::CLI11
  PRIVATE crashlab_build_flags)

# `crashlab` pulls from these archives only the objects `simulate` needs, and
# --as-needed drops the shared libraries none of them uses (Ceres): a test
# (Startup.CrashlabLoadsNeitherCeresNorVideo) checks.
add_executable(crashlab main.cc)
target_link_libraries(crashlab PRIVATE crashlab_cli_common crashlab_build_flags)
target_link_options(crashlab PRIVATE -Wl,--as-needed)

add_executable(crashlab-fit main_fit.cc)
target_link_libraries(crashlab-fit PRIVATE crashlab_cli_common crashlab_build_flags)
target_link_options(crashlab-fit PRIVATE -Wl,--as-needed)

add_library(crashlab_cli_video STATIC
  batch_command.cc
  calibrate_command.cc
  demo_command.cc
  homework_command.cc
  identify_command.cc
  markers_command.cc
  print_track.cc
  reconstruct_command.cc
  render_command.cc
  report_command.cc
  sweep_command.cc
  track_command.cc
)
target_link_libraries(crashlab_cli_video
  PUBLIC crashlab_cli_common crashlab::pipeline_video
  PRIVATE crashlab_build_flags)

add_executable(crashlab-video main_video.cc)
target_link_libraries(crashlab-video PRIVATE crashlab_cli_video crashlab_build_flags)
set_target_properties(crashlab crashlab-fit crashlab-video PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `crashlab` runs the others: building it builds them all.
add_dependencies(crashlab crashlab-fit crashlab-video)
