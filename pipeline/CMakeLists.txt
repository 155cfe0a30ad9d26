# The pipeline: the stages the commands chain (simulate, render, track, fit,
# reconstruct, the demo), each an Options struct with Check() and a result.
# Outputs are staged (core/output_dir.h); progress is a callback.
file(READ ${PROJECT_SOURCE_DIR}/datasets/scenarios/t-bone.yaml TBONE_YAML)
configure_file(bundled_scenarios.cc.in ${CMAKE_CURRENT_BINARY_DIR}/bundled_scenarios.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/datasets/scenarios/t-bone.yaml)

# The stages that need no video: the `crashlab` executable links only these,
# so it starts without loading OpenCV.
add_library(crashlab_pipeline
  fit.cc
  homework_momentum.cc
  momentum.cc
  simulate.cc
)
add_library(crashlab::pipeline ALIAS crashlab_pipeline)
# Public headers (installed as include/crashlab/pipeline/); the others are internal.
target_sources(crashlab_pipeline PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    fit.h homework_momentum.h momentum.h progress.h simulate.h)
set_target_properties(crashlab_pipeline PROPERTIES EXPORT_NAME pipeline)
target_compile_features(crashlab_pipeline PUBLIC cxx_std_20)
target_link_libraries(crashlab_pipeline
  PUBLIC crashlab::core crashlab::sim crashlab::estimation crashlab::homework
  PRIVATE crashlab_build_flags)

# The stages on footage.
add_library(crashlab_pipeline_video
  batch.cc
  batch_inputs.cc
  batch_rows.cc
  merge.cc
  shard.cc
  sweep.cc
  calibrate.cc
  demo.cc
  homework_check.cc
  homework_make.cc
  homework_outcome.cc
  identify.cc
  markers.cc
  reconstruct.cc
  render.cc
  report.cc
  track.cc
  ${CMAKE_CURRENT_BINARY_DIR}/bundled_scenarios.cc
)
add_library(crashlab::pipeline_video ALIAS crashlab_pipeline_video)
# Public headers (installed as include/crashlab/pipeline/); the others are internal.
target_sources(crashlab_pipeline_video PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    bundled_scenarios.h calibrate.h demo.h homework.h identify.h markers.h reconstruct.h
    render.h report.h track.h)
set_target_properties(crashlab_pipeline_video PROPERTIES EXPORT_NAME pipeline_video)
target_compile_features(crashlab_pipeline_video PUBLIC cxx_std_20)
target_link_libraries(crashlab_pipeline_video
  PUBLIC crashlab::pipeline crashlab::video crashlab::report
  PRIVATE crashlab_build_flags)
