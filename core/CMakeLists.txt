add_library(crashlab_core
  csv.cc
  error.cc
  estimate.cc
  events.cc
  input_file.cc
  interrupt.cc
  output_dir.cc
  random.cc
  scenario.cc
  tracks.cc
  trajectory.cc
  yaml_reader.cc
  zip_archive.cc
)
add_library(crashlab::core ALIAS crashlab_core)
target_include_directories(crashlab_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(crashlab_core PUBLIC cxx_std_20)
target_link_libraries(crashlab_core
  PUBLIC crashlab_yaml nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads PkgConfig::LIBZIP crashlab_build_flags)
