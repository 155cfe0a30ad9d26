add_library(crashlab_sim
  contact_episodes.cc
  controller.cc
  drivetrain.cc
  staging.cc
  light_sensor.cc
  simulation.cc
)
add_library(crashlab::sim ALIAS crashlab_sim)
target_compile_features(crashlab_sim PUBLIC cxx_std_20)
target_link_libraries(crashlab_sim
  PUBLIC crashlab::core
  PRIVATE PkgConfig::BULLET crashlab_build_flags)
