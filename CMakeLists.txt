cmake_minimum_required(VERSION 3.25)
project(crashlab VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------- options
option(CRASHLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CRASHLAB_BUILD_TESTS "Build the test suite" ON)
option(CRASHLAB_BUILD_BENCH "Build the benchmarks" ON)
option(CRASHLAB_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; scripts/fuzz.sh)" OFF)
# Not under the sanitizers or libFuzzer by default: an instrumented extension
# only loads into a Python started with the sanitizer runtime preloaded.
if(CRASHLAB_SANITIZE OR CRASHLAB_FUZZ)
  set(crashlab_python_default OFF)
else()
  set(crashlab_python_default ON)
endif()
option(CRASHLAB_PYTHON "Build the crashlab Python module (python/, pybind11)" ${crashlab_python_default})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# ---------------------------------------------------------------- dependencies (all in one place)
find_package(PkgConfig REQUIRED)
# Debian ships Bullet twice; the *-float64 libraries are its double-precision build.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco video objdetect tracking)
find_package(yaml-cpp REQUIRED)
# libyaml (the reference C parser) vets YAML text before yaml-cpp reads it (core/yaml_reader.cc).
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
# Both YAML libraries are linked statically into executables where Debian
# ships the archives: on this kind of machine each shared library costs about
# a millisecond of start-up, a twentieth of a whole `crashlab simulate`
# (docs/layout.md, Start-up).
add_library(crashlab_yaml INTERFACE)
set_target_properties(crashlab_yaml PROPERTIES EXPORT_NAME yaml)
find_library(YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
find_library(LIBYAML_ARCHIVE NAMES libyaml.a)
if(YAML_CPP_ARCHIVE AND LIBYAML_ARCHIVE)
  # Executables only: Debian builds the archives without -fPIC, so a shared
  # object (the Python module) links the shared libraries, and so does
  # whatever links an installed crashlab.
  set(crashlab_exe "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  target_include_directories(crashlab_yaml
    INTERFACE "$<BUILD_INTERFACE:$<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>>"
              "$<BUILD_INTERFACE:${LIBYAML_INCLUDE_DIRS}>")
  target_link_libraries(crashlab_yaml INTERFACE
    "$<BUILD_INTERFACE:$<IF:${crashlab_exe},${YAML_CPP_ARCHIVE},yaml-cpp>>"
    "$<BUILD_INTERFACE:$<IF:${crashlab_exe},${LIBYAML_ARCHIVE},PkgConfig::LIBYAML>>"
    "$<INSTALL_INTERFACE:yaml-cpp>" "$<INSTALL_INTERFACE:PkgConfig::LIBYAML>")
else()
  target_link_libraries(crashlab_yaml INTERFACE yaml-cpp PkgConfig::LIBYAML)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# pugixml reads Tracker (.trk) projects (video/trk.cc).
find_package(pugixml REQUIRED)
find_package(JPEG REQUIRED)  # video/image_check.cc: damaged JPEG frames
# libavformat (FFmpeg, already under OpenCV's videoio) reads the container's
# presentation timestamps (video/container_time.h).
pkg_check_modules(LIBAVFORMAT REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
# libzip opens zip archives (core/zip_archive.cc): Tracker bundles (.trz), a class's zipped submissions.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(Threads REQUIRED)
if(CRASHLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CRASHLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
if(CRASHLAB_PYTHON)
  # Debian's pybind11-dev, python3-numpy and python3-pytest serve Debian's
  # python3; one found first on PATH (pyenv, a venv) may lack numpy.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

# ---------------------------------------------------------------- shared compile settings
# One interface target carries warnings and sanitizers; every crashlab target links it PRIVATE.
add_library(crashlab_build_flags INTERFACE)
set_target_properties(crashlab_build_flags PROPERTIES EXPORT_NAME build_flags)
target_compile_options(crashlab_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
if(CRASHLAB_SANITIZE)
  target_compile_options(crashlab_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(crashlab_build_flags INTERFACE -fsanitize=address,undefined)
  # Eigen assumes malloc is not 16-byte aligned under ASan and then frees with
  # its own bookkeeping, which breaks on Eigen objects that Ceres (built
  # without ASan) allocated. glibc's and ASan's malloc both align to 16 bytes.
  target_compile_definitions(crashlab_build_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(CRASHLAB_FUZZ)
  target_compile_options(crashlab_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(crashlab_build_flags INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(crashlab_build_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# The Python module is a shared object that links the module libraries, so
# they are position-independent code when it is built (executables and tests
# keep the compiler's default, PIE). -fno-semantic-interposition keeps the
# inlining and interprocedural optimisation that -fPIC would otherwise give
# up on every exported function (docs/layout.md, Installing).
target_compile_options(crashlab_build_flags INTERFACE
  "$<$<BOOL:$<TARGET_PROPERTY:POSITION_INDEPENDENT_CODE>>:-fno-semantic-interposition>")

# ---------------------------------------------------------------- modules
set(CMAKE_POSITION_INDEPENDENT_CODE ${CRASHLAB_PYTHON})
add_subdirectory(core)
add_subdirectory(report)
add_subdirectory(homework)
add_subdirectory(sim)
add_subdirectory(video)
add_subdirectory(estimation)
add_subdirectory(pipeline)
unset(CMAKE_POSITION_INDEPENDENT_CODE)
add_subdirectory(cli)
if(CRASHLAB_PYTHON)
  add_subdirectory(python)
endif()

# ---------------------------------------------------------------- install
# cmake --install: the libraries, their public headers (include/crashlab/),
# the executables and the CMake package (find_package(crashlab): one imported
# target per module, crashlab::core, crashlab::sim, ...; cmake/crashlabConfig.cmake.in).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CRASHLAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/crashlab)
install(TARGETS crashlab_core crashlab_sim crashlab_homework crashlab_report crashlab_video
                crashlab_estimation crashlab_pipeline crashlab_pipeline_video
                crashlab_yaml crashlab_build_flags
        EXPORT crashlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crashlab)
install(TARGETS crashlab crashlab-fit crashlab-video RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT crashlabTargets NAMESPACE crashlab:: DESTINATION ${CRASHLAB_CMAKE_DIR})
# A sanitizer build's libraries need the sanitizers' runtime wherever they are
# linked: the package adds these link options (none in a normal build).
get_target_property(CRASHLAB_LINK_OPTIONS crashlab_build_flags INTERFACE_LINK_OPTIONS)
if(NOT CRASHLAB_LINK_OPTIONS)
  set(CRASHLAB_LINK_OPTIONS "")
endif()
configure_package_config_file(cmake/crashlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/crashlabConfig.cmake INSTALL_DESTINATION ${CRASHLAB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/crashlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/crashlabConfig.cmake
              ${PROJECT_BINARY_DIR}/crashlabConfigVersion.cmake
        DESTINATION ${CRASHLAB_CMAKE_DIR})

if(CRASHLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRASHLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CRASHLAB_FUZZ)
  add_subdirectory(fuzz)
endif()
