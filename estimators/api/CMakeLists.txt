# The estimator API: the Estimator interface, the Registry, the step loop and the plugin entry
# point. Core only: a plugin links this (with core), never the built-in families and their solvers
# (SDPA with MUMPS and OpenBLAS, NLopt), which live in bb::estimators one folder up.
bb_add_library(estimator_api
  SOURCES
    src/estimator.cc
    src/registry.cc
  DEPS bb::core fmt::fmt)

# bb/estimators/plugin_version.h: the version a plugin's descriptor carries (installed by
# cmake/BbInstall.cmake from this folder).
set(BB_ESTIMATOR_API_GENERATED ${CMAKE_BINARY_DIR}/generated/estimator_api)
configure_file(plugin_version.h.in ${BB_ESTIMATOR_API_GENERATED}/bb/estimators/plugin_version.h
               @ONLY)
target_include_directories(bb_estimator_api PUBLIC $<BUILD_INTERFACE:${BB_ESTIMATOR_API_GENERATED}>)
