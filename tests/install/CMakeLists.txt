# The installed package end to end (label `install`): install this build into a temporary prefix,
# build examples/plugin-estimator against it in a folder of its own, run the example's conformance
# test, then the installed beliefbench with the example plugin (list, and a small suite through its
# estimator), and with the Python module the installed package imported from the prefix, loading
# the same plugin. run_install_test.cmake does the steps; `ctest -L install` runs it alone.
set(bb_install_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(bb_launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(bb_launcher ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME install_plugin_example
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/plugin-estimator
                 -DWORK=${bb_install_work}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -DLAUNCHER=${bb_launcher}
                 -DSANITIZE=${BB_SANITIZE}
                 -DVERSION=${PROJECT_VERSION}
                 -DPYTHON=$<$<BOOL:${BB_PYTHON}>:${Python3_EXECUTABLE}>
                 -DPYTHON_DIR=${BB_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
# The install step reads every installed target, so the test needs the whole build; under a
# sanitizer it says why it skips.
set_tests_properties(install_plugin_example PROPERTIES
  LABELS install TIMEOUT 300 SKIP_REGULAR_EXPRESSION "^SKIPPED: ")
