# CHOLMOD from SuiteSparse (Debian libsuitesparse-dev). Debian 12's SuiteSparse 5.12 ships neither
# a CMake config nor a pkg-config file, so the header folder and the libraries are found here and
# exposed as the imported target CHOLMOD::cholmod (Eigen's <Eigen/CholmodSupport> includes
# <cholmod.h> from that folder). The shared libcholmod links its own AMD, COLAMD, CAMD, CCOLAMD,
# METIS and BLAS/LAPACK; suitesparseconfig is named because the headers call into it.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(CHOLMOD_SUITESPARSECONFIG_LIBRARY suitesparseconfig)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(
  CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_SUITESPARSECONFIG_LIBRARY CHOLMOD_INCLUDE_DIR)

if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::cholmod)
  add_library(CHOLMOD::cholmod UNKNOWN IMPORTED)
  set_target_properties(
    CHOLMOD::cholmod
    PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
               INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
               INTERFACE_LINK_LIBRARIES "${CHOLMOD_SUITESPARSECONFIG_LIBRARY}")
endif()
