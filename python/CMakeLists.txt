# The crashlab Python module (docs/python.md): pybind11 over pipeline/, built
# into build/python/ (PYTHONPATH=build/python). The libraries it links are
# compiled position-independent for it (the top-level CMakeLists.txt).
# NO_EXTRAS: no link-time optimisation of the bindings (glue; the work is in
# the libraries) and no strip.
pybind11_add_module(crashlab_python MODULE NO_EXTRAS
  convert.cc
  module.cc
  stages.cc
)
set_target_properties(crashlab_python PROPERTIES
  OUTPUT_NAME crashlab
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(crashlab_python PRIVATE CRASHLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(crashlab_python PRIVATE crashlab::pipeline_video crashlab_build_flags)
