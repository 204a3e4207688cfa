# The Python module `beliefbench` (docs/python.md): the pure-Python package in beliefbench/ and its
# extension beliefbench/_core, a pybind11 module over the static libraries, assembled in
# <build>/python so that PYTHONPATH=<build>/python imports it, and installed with the package.
set(bb_python_package_dir ${CMAKE_BINARY_DIR}/python/beliefbench)

pybind11_add_module(bb_python_core MODULE
  src/array_convert.cc
  src/estimate_binding.cc
  src/estimator_binding.cc
  src/errors.cc
  src/falsify_binding.cc
  src/interrupt_guard.cc
  src/model_binding.cc
  src/module.cc
  src/param_dict.cc
  src/python_args.cc
  src/python_yaml.cc
  src/suite_binding.cc
  src/task_binding.cc
  src/trajectory_arrays.cc)
set_target_properties(bb_python_core PROPERTIES OUTPUT_NAME _core
                                                LIBRARY_OUTPUT_DIRECTORY ${bb_python_package_dir})
target_link_libraries(bb_python_core PRIVATE bb::suites bb::reports bb::envs bb::estimators
                                             bb::policies bb::core fmt::fmt yaml-cpp
                                             nlohmann_json::nlohmann_json)
target_compile_options(bb_python_core PRIVATE ${BB_WARNINGS} -Werror)

# The pure-Python part, copied next to the extension (configure_file re-copies it when it changes).
set(bb_python_sources __init__.py belief_wrapper.py)
foreach(file IN LISTS bb_python_sources)
  configure_file(beliefbench/${file} ${bb_python_package_dir}/${file} COPYONLY)
endforeach()

# BB_PYTHON_INSTALL_DIR: set in the top-level CMakeLists.txt (the install test reads it too).
install(TARGETS bb_python_core LIBRARY DESTINATION ${BB_PYTHON_INSTALL_DIR}/beliefbench)
list(TRANSFORM bb_python_sources PREPEND ${bb_python_package_dir}/)
install(FILES ${bb_python_sources} DESTINATION ${BB_PYTHON_INSTALL_DIR}/beliefbench)

if(BB_BUILD_TESTS)
  # The pytest suite (python/tests), one ctest test, against the module in the build folder and
  # the executable beside it (the bit-identical comparisons run `beliefbench estimate`).
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BB_EXECUTABLE=$<TARGET_FILE:beliefbench>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600 LABELS python)
endif()
