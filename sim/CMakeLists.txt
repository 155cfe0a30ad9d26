add_library(crashlab_sim
  contact_episodes.cc
  controller.cc
  drivetrain.cc
  staging.cc
  light_sensor.cc
  simulation.cc
)
add_library(crashlab::sim ALIAS crashlab_sim)
# Public headers (installed as include/crashlab/sim/); the others are internal.
target_sources(crashlab_sim PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    contact_episodes.h controller.h drivetrain.h light_sensor.h simulation.h staging.h)
set_target_properties(crashlab_sim PROPERTIES EXPORT_NAME sim)
target_compile_features(crashlab_sim PUBLIC cxx_std_20)
target_link_libraries(crashlab_sim
  PUBLIC crashlab::core
  PRIVATE PkgConfig::BULLET crashlab_build_flags)
