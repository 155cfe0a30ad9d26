# Two executables over the same commands (cli/commands.h): `crashlab` holds
# the commands that need no video and starts in milliseconds; it hands the
# others to `crashlab-video`, which holds them all.
add_library(crashlab_cli_common STATIC
  app.cc
  fit_command.cc
  momentum_command.cc
  print.cc
  simulate_command.cc
)
target_link_libraries(crashlab_cli_common
  PUBLIC crashlab::pipeline CLI11::CLI11
  PRIVATE crashlab_build_flags)

add_executable(crashlab main.cc)
target_link_libraries(crashlab PRIVATE crashlab_cli_common crashlab_build_flags)
# Only the libraries it uses are loaded at start-up.
target_link_options(crashlab PRIVATE -Wl,--as-needed)

add_library(crashlab_cli_video STATIC
  calibrate_command.cc
  demo_command.cc
  markers_command.cc
  print_track.cc
  reconstruct_command.cc
  render_command.cc
  track_command.cc
)
target_link_libraries(crashlab_cli_video
  PUBLIC crashlab_cli_common crashlab::pipeline_video
  PRIVATE crashlab_build_flags)

add_executable(crashlab-video main_video.cc)
target_link_libraries(crashlab-video PRIVATE crashlab_cli_video crashlab_build_flags)
set_target_properties(crashlab crashlab-video PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `crashlab` runs crashlab-video for the video commands: build both.
add_dependencies(crashlab crashlab-video)
