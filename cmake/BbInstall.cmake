# The installed CMake package: `cmake --install build --prefix P`, then in another project
# `find_package(beliefbench CONFIG)` gives the imported targets a plugin links (docs/plugins.md):
#
#   beliefbench::estimator_api  the Estimator interface, the Registry, the step loop, the plugin
#                               entry point (bb/estimators/plugin.h), with beliefbench::core
#   beliefbench::policies       the Policy interface and its registry, for a plugin with policies
#   beliefbench::conformance    the estimator conformance suite (with envs, verify, yaml and the
#                               allocation counter), when the build has the tests
#
# and the beliefbench executable in P/bin. None of them needs SDPA (MUMPS, OpenBLAS) or NLopt:
# those stay with the built-in families (bb::estimators) and the falsifier's search
# (bb::verify_search), which are not installed. Included last by the top-level CMakeLists.txt,
# never in the fuzz build.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(bb_exported bb_core bb_estimator_api bb_policies)
if(TARGET bb_conformance)
  list(APPEND bb_exported bb_yaml bb_envs bb_verify bb_alloc_counter bb_conformance)
endif()

foreach(target IN LISTS bb_exported)
  string(REGEX REPLACE "^bb_" "" export_name ${target})
  # A plugin is a shared library, so what it links must be position-independent code. No semantic
  # interposition: these functions are never replaced at load time (the executable exports none
  # of them), so the compiler may keep inlining them as it does in position-dependent code.
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${export_name})
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
endforeach()

# What must agree between the host and a plugin beyond the headers: the instruction set (Eigen's
# packets and alignment), the floating-point contraction, and the sanitizers of a BB_SANITIZE
# build. The installed targets carry them to the plugin's compile and link lines; inside this build
# the same flags come from add_compile_options.
set(bb_abi_compile_options ${bb_arch_flag} -ffp-contract=off -fno-math-errno)
set(bb_abi_link_options "")
if(BB_SANITIZE)
  list(APPEND bb_abi_compile_options -fsanitize=address,undefined -fno-omit-frame-pointer
       -fno-sanitize-recover=all)
  list(APPEND bb_abi_link_options -fsanitize=address,undefined)
endif()
target_compile_options(bb_core INTERFACE "$<INSTALL_INTERFACE:${bb_abi_compile_options}>")
target_link_options(bb_core INTERFACE "$<INSTALL_INTERFACE:${bb_abi_link_options}>")

set(bb_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/beliefbench)
install(TARGETS ${bb_exported} EXPORT beliefbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS beliefbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT beliefbenchTargets NAMESPACE beliefbench:: DESTINATION ${bb_cmake_dir})

# The headers of the exported libraries, and nothing of the built-in families (estimators/include)
# or of the search (falsify.h), whose code is not installed.
set(bb_header_dirs core estimators/api policies)
if(TARGET bb_conformance)
  list(APPEND bb_header_dirs yaml envs verify conformance)
endif()
foreach(dir IN LISTS bb_header_dirs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN falsify.h EXCLUDE)
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/generated/estimator_api/bb/estimators/plugin_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bb/estimators)

if(TARGET bb_conformance)
  set(BB_PACKAGE_HAS_CONFORMANCE ON)
else()
  set(BB_PACKAGE_HAS_CONFORMANCE OFF)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/beliefbenchConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/beliefbenchConfig.cmake
                              INSTALL_DESTINATION ${bb_cmake_dir} PATH_VARS CMAKE_INSTALL_BINDIR)
# The plugin check compares the exact version anyway (bb/estimators/plugin.h); the package says
# so up front: only this version satisfies find_package(beliefbench X.Y.Z).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/beliefbenchConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/beliefbenchConfig.cmake
              ${CMAKE_BINARY_DIR}/package/beliefbenchConfigVersion.cmake
        DESTINATION ${bb_cmake_dir})
