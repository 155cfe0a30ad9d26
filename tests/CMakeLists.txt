# One helper adds a test: crashlab_add_test(NAME SOURCES... LIBS...).
# Tests run from the project root so they can find datasets/ (real footage included).
include(GoogleTest)
function(crashlab_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} crashlab_test_main crashlab_build_flags)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "CRASHLAB_BIN=$<TARGET_FILE:crashlab>"
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_library(crashlab_test_main STATIC test_main.cc)
target_link_libraries(crashlab_test_main PUBLIC GTest::gtest PRIVATE crashlab_build_flags)
target_compile_features(crashlab_test_main PUBLIC cxx_std_20)

crashlab_add_test(core_tests
  SOURCES core/scenario_test.cc core/random_test.cc core/output_dir_test.cc core/trajectory_test.cc
          core/csv_test.cc core/estimate_test.cc core/parallel_test.cc
  LIBS crashlab::core)

crashlab_add_test(sim_tests
  SOURCES sim/controller_test.cc sim/drivetrain_test.cc sim/vehicle_test.cc sim/impact_test.cc
    sim/passive_test.cc sim/staging_test.cc
  LIBS crashlab::sim)

crashlab_add_test(e2e_tests
  SOURCES e2e/simulate_cli_test.cc e2e/reconstruct_cli_test.cc e2e/robustness_cli_test.cc
          e2e/identify_cli_test.cc e2e/first_hour_test.cc
          e2e/digits_test.cc
  LIBS crashlab::core crashlab::video crashlab::estimation)
add_dependencies(e2e_tests crashlab)

# Every malformed and hostile input of scripts/hostile_inputs.sh (the quick
# set: the slow renders are in .ci/run's full pass).
add_test(NAME HostileInputs
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/hostile_inputs.sh ${PROJECT_BINARY_DIR} --quick)
set_tests_properties(HostileInputs PROPERTIES TIMEOUT 900)

# The report page: its writer (report/), then the command on rendered and
# simulated folders with the page opened in headless Chromium (needs the
# `chromium` package: scripts/setup.sh).
crashlab_add_test(report_tests
  SOURCES report/svg_test.cc report/summary_test.cc report/hypothesis_paths_test.cc
  LIBS crashlab::report)
crashlab_add_test(report_e2e_tests
  SOURCES e2e/report_test.cc
  LIBS crashlab::core opencv_core opencv_imgcodecs)
add_dependencies(report_e2e_tests crashlab)
# The printable sheets printed to PDF by headless Chromium and rendered by
# poppler's pdftoppm (the `chromium` and `poppler-utils` packages:
# scripts/setup.sh): the page's size, the scale bar and the tags measured.
crashlab_add_test(sheets_e2e_tests
  SOURCES e2e/sheets_print_test.cc
  LIBS opencv_core opencv_imgcodecs opencv_imgproc opencv_aruco)
add_dependencies(sheets_e2e_tests crashlab)

# video: Tracker projects, camera model, tracking (the real footage of datasets/real).
crashlab_add_test(video_tests
  SOURCES video/trk_test.cc video/marks_frame_test.cc video/camera_test.cc video/tracker_test.cc
          video/track_cli_test.cc
          video/morphology_test.cc video/tag_alignment_test.cc
          video/render_options_test.cc video/clip_test.cc
  LIBS crashlab::video crashlab::pipeline_video opencv_core opencv_imgproc opencv_imgcodecs
       opencv_videoio opencv_tracking opencv_aruco PkgConfig::LIBZIP)
add_dependencies(video_tests crashlab)

# Rendered footage tracked end to end against ground truth (two renders per
# scenario and view; a subset under sanitizers, see the test's header).
crashlab_add_test(rendered_tracking_tests
  SOURCES video/rendered_tracking_test.cc
  LIBS crashlab::video crashlab::sim opencv_core opencv_videoio opencv_tracking)

# estimation: momentum problems, motion-model fits (and their CLI commands).
crashlab_add_test(estimation_tests
  SOURCES estimation/momentum_test.cc estimation/momentum_cli_test.cc
    estimation/momentum_answer_test.cc
          estimation/motion_fit_test.cc estimation/reconstruction_test.cc
          estimation/fit_cli_test.cc estimation/verdict_test.cc
  LIBS crashlab::estimation Ceres::ceres)
add_dependencies(estimation_tests crashlab)

# Estimation checked against the simulator: simulation in the loop, speeds at impact.
crashlab_add_test(estimation_sim_tests
  SOURCES estimation/sim_fit_test.cc estimation/sim_fit_layout_test.cc
          estimation/impact_speed_test.cc estimation/braitenberg_model_test.cc
          estimation/contact_point_test.cc estimation/identify_test.cc
          estimation/sim_fit_answer_test.cc estimation/contact_distance_test.cc
  LIBS crashlab::estimation crashlab::sim)

# Camera calibration on synthetic views of known cameras; printable marker sheets.
crashlab_add_test(calibration_tests
  SOURCES video/calibration_test.cc video/markers_test.cc
  LIBS crashlab::video opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_aruco)

# The real two-carts clip: motion tracking with Tracker's calibration, and the
# motion fit's choice of model, against Tracker's hand marks.
crashlab_add_test(real_footage_tests
  SOURCES e2e/real_carts_test.cc
  LIBS crashlab::estimation crashlab::video)

# Reconstruction from rendered footage against the simulator's truth (a subset
# under sanitizers, see the test's header).
crashlab_add_test(rendered_reconstruction_tests
  SOURCES e2e/rendered_reconstruction_test.cc e2e/classroom_test.cc
  LIBS crashlab::estimation crashlab::video crashlab::sim)
add_dependencies(rendered_reconstruction_tests crashlab)

# No source file over 800 lines, no function over 150 (docs/layout.md).
file(GLOB_RECURSE crashlab_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/core/*.cc ${PROJECT_SOURCE_DIR}/core/*.h
     ${PROJECT_SOURCE_DIR}/report/*.cc ${PROJECT_SOURCE_DIR}/report/*.h
     ${PROJECT_SOURCE_DIR}/homework/*.cc ${PROJECT_SOURCE_DIR}/homework/*.h
     ${PROJECT_SOURCE_DIR}/sim/*.cc ${PROJECT_SOURCE_DIR}/sim/*.h
     ${PROJECT_SOURCE_DIR}/video/*.cc ${PROJECT_SOURCE_DIR}/video/*.h
     ${PROJECT_SOURCE_DIR}/estimation/*.cc ${PROJECT_SOURCE_DIR}/estimation/*.h
     ${PROJECT_SOURCE_DIR}/pipeline/*.cc ${PROJECT_SOURCE_DIR}/pipeline/*.h
     ${PROJECT_SOURCE_DIR}/cli/*.cc ${PROJECT_SOURCE_DIR}/cli/*.h
     ${PROJECT_SOURCE_DIR}/python/*.cc ${PROJECT_SOURCE_DIR}/python/*.h
     ${PROJECT_SOURCE_DIR}/fuzz/*.cc ${PROJECT_SOURCE_DIR}/tests/*.cc ${PROJECT_SOURCE_DIR}/tests/*.h
     ${PROJECT_SOURCE_DIR}/bench/*.cc)
add_test(NAME SourceSizes
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --max 150 --max-file 800
                 ${crashlab_sources})

# homework: the grading unit (answers, units, rules, slips).
crashlab_add_test(homework_tests
  SOURCES homework/grading_test.cc
  LIBS crashlab::homework)
crashlab_add_test(homework_pipeline_tests
  SOURCES homework/class_test.cc homework/student_trk_test.cc
          homework/hostile_submissions_test.cc homework/homework_cli_test.cc
  LIBS crashlab::pipeline_video PkgConfig::LIBZIP)
add_dependencies(homework_pipeline_tests crashlab)

# Packaging and the cluster are tested in the plain build only: the
# sanitizer pass instruments crashlab's own code, which these two only run
# again (an installed sanitizer build, a Slurm job's environment, add nothing
# to what they check).
if(NOT CRASHLAB_SANITIZE)
# The install as another project sees it: cmake --install into a prefix of its
# own, then tests/install/consumer/ configured with find_package(crashlab),
# built and run on the T-bone, its output checked (tests/install/install_test.cmake).
add_test(NAME InstallConsumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/tests/install-test
                 -DSCENARIO=${PROJECT_SOURCE_DIR}/datasets/scenarios/t-bone.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(InstallConsumer PROPERTIES TIMEOUT 600)
endif()

# The Python module (python/): its pytest suite, the example of docs/python.md
# included (python/tests/test_docs.py), with PYTHONPATH at the build's module.
if(CRASHLAB_PYTHON)
  add_test(NAME PythonTests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider python/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(PythonTests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CRASHLAB_BIN=$<TARGET_FILE:crashlab>"
    TIMEOUT 900)
endif()

# crashlab batch and merge, end to end (a few seconds).
crashlab_add_test(batch_tests
  SOURCES e2e/batch_cli_test.cc
  LIBS crashlab::pipeline_video)
add_dependencies(batch_tests crashlab)

if(NOT CRASHLAB_SANITIZE)
# A real Slurm (tests/cluster/slurm_test.sh): a single-node cluster started on
# this machine, a 4-task array of `crashlab batch --shard K/4`, the merge
# byte-compared with the one-machine run. Skipped (77) only where Slurm cannot
# start (no root, the packages missing: scripts/setup.sh installs them).
add_test(NAME SlurmCluster
         COMMAND ${PROJECT_SOURCE_DIR}/tests/cluster/slurm_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(SlurmCluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 RUN_SERIAL TRUE)
endif()
