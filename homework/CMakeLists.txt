# The homework domain: reading an answer, units, rules, partial credit and
# the slip that explains a wrong answer; the spec and the roster; the key's
# questions and values; a class's submissions (CSV, YAML, JSON, .trk, zips).
# Core only (no OpenCV, no Ceres), so `momentum --answer` and `homework
# check` share it; the stages that make and check a homework are pipeline/'s.
add_library(crashlab_homework
  answer.cc
  grading.cc
  key.cc
  outcome.cc
  spec.cc
  submissions.cc
)
add_library(crashlab::homework ALIAS crashlab_homework)
# Public headers (installed as include/crashlab/homework/); the others are internal.
target_sources(crashlab_homework PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    grading.h key.h outcome.h spec.h submissions.h)
set_target_properties(crashlab_homework PROPERTIES EXPORT_NAME homework)
target_compile_features(crashlab_homework PUBLIC cxx_std_20)
target_link_libraries(crashlab_homework
  PUBLIC crashlab::core
  PRIVATE crashlab_build_flags)
