# FindUMFPACK: SuiteSparse 5 (Debian 12) ships neither a CMake config nor a pkg-config file for
# UMFPACK, so it is found by hand. Defines the imported target SuiteSparse::UMFPACK; with the
# shared library, libumfpack.so pulls in AMD, CHOLMOD, COLAMD and BLAS through its own
# dependencies. Installed beside mdplabConfig.cmake, which uses it for find_dependency.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(UMFPACK_LIBRARY umfpack)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(UMFPACK REQUIRED_VARS UMFPACK_LIBRARY UMFPACK_INCLUDE_DIR)
mark_as_advanced(UMFPACK_INCLUDE_DIR UMFPACK_LIBRARY)
if(UMFPACK_FOUND AND NOT TARGET SuiteSparse::UMFPACK)
  add_library(SuiteSparse::UMFPACK UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::UMFPACK PROPERTIES
    IMPORTED_LOCATION "${UMFPACK_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${UMFPACK_INCLUDE_DIR}")
endif()
