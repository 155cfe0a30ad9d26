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
# Public headers (installed as include/crashlab/core/); the others are internal.
target_sources(crashlab_core PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    csv.h error.h estimate.h events.h input_file.h interrupt.h output_dir.h parallel.h random.h
    scenario.h tracks.h trajectory.h units.h yaml_reader.h zip_archive.h)
set_target_properties(crashlab_core PROPERTIES EXPORT_NAME core)
target_compile_features(crashlab_core PUBLIC cxx_std_20)
target_link_libraries(crashlab_core
  PUBLIC crashlab_yaml nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads PkgConfig::LIBZIP crashlab_build_flags)
