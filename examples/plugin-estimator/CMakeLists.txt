# An out-of-tree beliefbench plugin: one estimator ("inflated", src/interval_box.cc) in a shared
# library that `beliefbench --plugin` loads, and its conformance test. Built against the installed
# package only:
#
#   cmake --install beliefbench/build --prefix /opt/beliefbench
#   cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=/opt/beliefbench -DCMAKE_BUILD_TYPE=Release
#   cmake --build build && build/interval_box_conformance_test
#   /opt/beliefbench/bin/beliefbench --plugin build/libbb_interval_box.so list
cmake_minimum_required(VERSION 3.25)
project(beliefbench_plugin_example LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The installed beliefbench this plugin is for: the beliefbench executable of the same install is
# the one that loads it (another version refuses it at load time). A project that pins a release
# writes find_package(beliefbench X.Y.Z EXACT ...); the package's version file accepts only X.Y.Z.
find_package(beliefbench REQUIRED CONFIG)

# The estimator and its registration, as a static library of position-independent code, shared
# by the plugin and by the test.
add_library(interval_box_estimator STATIC src/interval_box.cc)
target_include_directories(interval_box_estimator PUBLIC include)
target_link_libraries(interval_box_estimator PUBLIC beliefbench::estimator_api)
set_target_properties(interval_box_estimator PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The plugin: the entry point over the registration. --no-undefined: every symbol must resolve at
# link time, so a call into code the plugin does not link (a built-in family, say) fails here,
# not at dlopen.
add_library(bb_interval_box MODULE src/plugin.cc)
target_link_libraries(bb_interval_box PRIVATE interval_box_estimator)
target_link_options(bb_interval_box PRIVATE "LINKER:--no-undefined")
set_target_properties(bb_interval_box PROPERTIES PREFIX "lib")

# The conformance suite over the plugin's estimator, from the installed package.
enable_testing()
add_executable(interval_box_conformance_test tests/conformance_test.cc)
target_link_libraries(interval_box_conformance_test PRIVATE interval_box_estimator beliefbench::conformance
                                                        GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(interval_box_conformance_test)
