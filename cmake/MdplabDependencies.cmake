# Every dependency comes from Debian 12 packages (see scripts/install-deps.sh); nothing is
# vendored or fetched at build time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(fmt 9 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Two configs are both called NLopt; the C++ one lives in cmake/nlopt_cxx.
find_package(NLopt 2.7 CONFIG REQUIRED
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)

# SuiteSparse 5.12 ships no CMake config and no pkg-config file: cmake/FindUMFPACK.cmake.
find_package(UMFPACK MODULE REQUIRED)

# COIN-OR Clp: pkg-config only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)

# PETSc and MPI for the distributed backend (lib/mdp/distributed, `--backend petsc`): AUTO
# builds it when both are found, ON requires them, OFF leaves them out. The core never sees
# them; a build without them says the backend is absent.
set(MDPLAB_WITH_PETSC AUTO CACHE STRING "Build the PETSc/MPI backend: AUTO, ON or OFF")
set_property(CACHE MDPLAB_WITH_PETSC PROPERTY STRINGS AUTO ON OFF)
set(MDPLAB_HAVE_PETSC OFF)
if(NOT MDPLAB_WITH_PETSC STREQUAL "OFF")
  if(MDPLAB_WITH_PETSC STREQUAL "ON")
    set(_mdplab_petsc_required REQUIRED)
  endif()
  find_package(MPI COMPONENTS C ${_mdplab_petsc_required})
  pkg_check_modules(PETSC ${_mdplab_petsc_required} IMPORTED_TARGET PETSc)
  if(MPI_C_FOUND AND PETSC_FOUND)
    set(MDPLAB_HAVE_PETSC ON)
    message(STATUS "mdplab: the PETSc ${PETSC_VERSION} backend is built (MDPLAB_WITH_PETSC=${MDPLAB_WITH_PETSC})")
  else()
    message(STATUS "mdplab: PETSc or MPI not found: the petsc backend is left out")
  endif()
endif()
