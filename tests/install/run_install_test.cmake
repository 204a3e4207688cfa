# The steps of the install_plugin_example test (tests/install/CMakeLists.txt). Each failure stops
# the test with the step's output.
if(SANITIZE)
  # The installed targets carry the sanitizer flags, but the example's conformance test under
  # ASan takes minutes on a loaded 2-core machine; the Release build runs this test.
  message("SKIPPED: the install test runs in the Release build (scripts/test), not under "
          "BB_SANITIZE")
  return()
endif()

function(step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK}/prefix)
set(example_build ${WORK}/example-build)
file(REMOVE_RECURSE ${prefix} ${WORK}/run)
file(MAKE_DIRECTORY ${WORK}/run)

step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/beliefbench include/bb/estimators/plugin.h include/bb/estimators/plugin_version.h
             lib/cmake/beliefbench/beliefbenchConfig.cmake
             lib/cmake/beliefbench/beliefbenchConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()
# The version file answers for this version only.
file(READ ${prefix}/lib/cmake/beliefbench/beliefbenchConfigVersion.cmake version_file)
if(NOT version_file MATCHES "set\\(PACKAGE_VERSION \"${VERSION}\"\\)")
  message(FATAL_ERROR "beliefbenchConfigVersion.cmake does not name version ${VERSION}")
endif()
# Nothing of the built-in families is installed.
if(EXISTS ${prefix}/include/bb/estimators/set_membership)
  message(FATAL_ERROR "the install has the built-in families' headers")
endif()

set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
# The example's own build folder, kept between runs (ccache and Ninja make a second run fast);
# the prefix it reads was rewritten above, so CMake reconfigures from it.
step("configure the example" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build} -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX} ${launcher}
     -DCMAKE_PREFIX_PATH=${prefix} -Dbeliefbench_DIR=${prefix}/lib/cmake/beliefbench)
step("build the example" ${CMAKE_COMMAND} --build ${example_build} -j 2)

set(plugin ${example_build}/libbb_interval_box.so)
# The plugin needs none of the built-ins' solvers.
step("readelf" readelf -d ${plugin})
foreach(library sdpa dmumps mumps openblas blas lapack nlopt)
  if(step_output MATCHES "NEEDED[^\n]*${library}")
    message(FATAL_ERROR "the plugin links ${library}:\n${step_output}")
  endif()
endforeach()

# Nor does anything the example links or compiles with: SDPA is a static archive, which leaves no
# NEEDED entry, so the build rules are read too.
file(GLOB example_rules ${example_build}/build.ninja ${example_build}/CMakeFiles/rules.ninja)
foreach(rules IN LISTS example_rules)
  file(READ ${rules} text)
  string(TOLOWER "${text}" text)
  foreach(library sdpa mumps openblas nlopt)
    if(text MATCHES "${library}")
      message(FATAL_ERROR "the example's build (${rules}) names ${library}")
    endif()
  endforeach()
endforeach()

step("the example's conformance test" ${example_build}/interval_box_conformance_test)
if(NOT step_output MATCHES "PASSED")
  message(FATAL_ERROR "the conformance test passed nothing:\n${step_output}")
endif()

set(beliefbench ${prefix}/bin/beliefbench)
step("beliefbench --plugin list" ${beliefbench} --plugin ${plugin} list)
if(NOT step_output MATCHES "interval-box \\(guaranteed\\)")
  message(FATAL_ERROR "list does not show interval-box:\n${step_output}")
endif()

file(WRITE ${WORK}/run/suite.yaml [=[
name: plugin-example
seed: 11
trials: 20
steps: 50
scenarios:
  - type: constant-velocity
    noise: boundary
  - type: random-stable
    params: {state_dim: 3, input_dim: 1, obs_dim: 2, spectral_radius: 0.9, seed: 2}
    noise: vertex
estimators:
  - type: interval-box
]=])
step("beliefbench --plugin run" ${beliefbench} --plugin ${plugin} run ${WORK}/run/suite.yaml
     --out ${WORK}/run/results --threads 2 --quiet)
file(READ ${WORK}/run/results/results.json results)
string(JSON cells LENGTH "${results}" cells)
if(NOT cells EQUAL 2)
  message(FATAL_ERROR "results.json has ${cells} cells, expected 2")
endif()
math(EXPR last "${cells} - 1")
foreach(i RANGE ${last})
  string(JSON estimator GET "${results}" cells ${i} estimator)
  string(JSON held GET "${results}" cells ${i} guarantee_held)
  string(JSON guarantee GET "${results}" cells ${i} guarantee)
  string(JSON misses GET "${results}" cells ${i} misses)
  if(NOT estimator STREQUAL "interval-box" OR NOT guarantee STREQUAL "guaranteed" OR NOT held
     OR NOT misses EQUAL 0)
    message(FATAL_ERROR "cell ${i}: estimator ${estimator}, held ${held}, misses ${misses}")
  endif()
endforeach()

if(PYTHON)
  # The installed Python package, from the prefix alone: it imports, sees the plugin's estimator
  # once loaded, and runs it.
  file(WRITE ${WORK}/run/plugin_check.py [=[
import sys
import numpy as np
import beliefbench as bb
bb.load_plugin(sys.argv[1])
assert "interval-box" in [e["name"] for e in bb.estimators()], bb.estimators()
model = bb.Model.from_scenario("constant-velocity")
est = bb.make_estimator("interval-box", model)
est.update(np.zeros(model.obs_dim))
est.predict(np.zeros(model.input_dim))
print("python: interval-box", est.status, bb.__file__)
]=])
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_DIR})
  step("the installed Python module" ${PYTHON} ${WORK}/run/plugin_check.py ${plugin})
  if(NOT step_output MATCHES "python: interval-box ok ${prefix}/")
    message(FATAL_ERROR "the installed module did not run the plugin from the prefix:\n${step_output}")
  endif()
endif()
message(STATUS "the example plugin: built against the install, conformant, loaded, and it held")
