# The report page (report/report.h): HTML and inline SVG written from an output
# folder's files. No OpenCV, no estimation: the key frames come in as JPEG
# bytes, drawn by video/ (pipeline/report.cc), so the page's writer and its
# tests build and run without the video stack.
add_library(crashlab_report
  batch.cc
  homework.cc
  html.cc
  hypothesis_paths.cc
  identify_figure.cc
  key_frames.cc
  plots.cc
  report.cc
  source.cc
  summary.cc
  sweep.cc
  svg.cc
  tables.cc
)
add_library(crashlab::report ALIAS crashlab_report)
# Public headers (installed as include/crashlab/report/); the others are internal.
target_sources(crashlab_report PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    html.h hypothesis_paths.h report.h source.h svg.h)
set_target_properties(crashlab_report PROPERTIES EXPORT_NAME report)
target_compile_features(crashlab_report PUBLIC cxx_std_20)
target_link_libraries(crashlab_report
  PUBLIC crashlab::core nlohmann_json::nlohmann_json
  PRIVATE crashlab_build_flags)
