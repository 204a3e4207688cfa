# SDPA (Debian libsdpa-dev): a static libsdpa.a and the sequential MUMPS and BLAS/LAPACK it was
# built against. Debian ships no CMake config or pkg-config file for it, so the link line of
# /usr/share/sdpa/libexample/Makefile is reproduced here as the imported target SDPA::sdpa.
find_path(SDPA_INCLUDE_DIR sdpa_call.h)
find_path(SDPA_MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES mumps_seq)
find_library(SDPA_LIBRARY NAMES libsdpa.a sdpa)
find_library(SDPA_DMUMPS_LIBRARY dmumps_seq)
find_library(SDPA_MUMPS_COMMON_LIBRARY mumps_common_seq)
find_library(SDPA_PORD_LIBRARY pord_seq)
find_library(SDPA_MPISEQ_LIBRARY mpiseq_seq)
find_package(LAPACK REQUIRED)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(
  SDPA REQUIRED_VARS SDPA_LIBRARY SDPA_INCLUDE_DIR SDPA_MUMPS_INCLUDE_DIR SDPA_DMUMPS_LIBRARY
                     SDPA_MUMPS_COMMON_LIBRARY SDPA_PORD_LIBRARY SDPA_MPISEQ_LIBRARY)

if(SDPA_FOUND AND NOT TARGET SDPA::sdpa)
  add_library(SDPA::sdpa STATIC IMPORTED)
  set_target_properties(
    SDPA::sdpa
    PROPERTIES IMPORTED_LOCATION "${SDPA_LIBRARY}"
               INTERFACE_INCLUDE_DIRECTORIES "${SDPA_INCLUDE_DIR};${SDPA_MUMPS_INCLUDE_DIR}"
               INTERFACE_LINK_LIBRARIES
               "${SDPA_DMUMPS_LIBRARY};${SDPA_MUMPS_COMMON_LIBRARY};${SDPA_PORD_LIBRARY};${SDPA_MPISEQ_LIBRARY};${LAPACK_LIBRARIES};gfortran;Threads::Threads")
endif()
