# Estimation: momentum problems, motion-model fits, impact analysis. Ceres stays
# in the .cc files (no Ceres type in a public header).
add_library(crashlab_estimation
  brief_report.cc
  ceres_setup.cc
  check.cc
  contact_distance.cc
  contact_point.cc
  experiment.cc
  identify.cc
  identify_json.cc
  momentum.cc
  momentum_answer.cc
  momentum_json.cc
  momentum_model.cc
  momentum_problem.cc
  motion_fit.cc
  reconstruction.cc
  reconstruction_json.cc
  motion_csv.cc
  sim_fit.cc
  sim_fit_answer.cc
  sim_fit_impact.cc
  sim_fit_json.cc
  sim_fit_layout.cc
  sim_fit_residual.cc
  sim_fit_solve.cc
  sim_fit_uncertainty.cc
  verdict.cc
)
add_library(crashlab::estimation ALIAS crashlab_estimation)
# Public headers (installed as include/crashlab/estimation/); the others are internal.
target_sources(crashlab_estimation PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    contact_distance.h contact_point.h estimate.h experiment.h identify.h momentum.h
    momentum_answer.h motion_fit.h reconstruction.h sim_fit.h verdict.h)
set_target_properties(crashlab_estimation PROPERTIES EXPORT_NAME estimation)
target_compile_features(crashlab_estimation PUBLIC cxx_std_20)
target_link_libraries(crashlab_estimation
  PUBLIC crashlab::core
  PRIVATE crashlab::sim crashlab::homework Ceres::ceres Eigen3::Eigen crashlab_build_flags)
