# The core library (target mdplab::mdplab, namespace mdp): one folder per layer under mdp/ (see
# docs/architecture.md); headers beside their sources, included as <mdp/LAYER/NAME.hpp>.
file(GLOB_RECURSE MDPLAB_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdp/*.cpp)
# The distributed backend is its own target (PETSc and MPI stay out of the core).
list(FILTER MDPLAB_LIB_SOURCES EXCLUDE REGEX "/mdp/distributed/")
add_library(mdplab ${MDPLAB_LIB_SOURCES})
add_library(mdplab::mdplab ALIAS mdplab)
target_include_directories(mdplab PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mdplab
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:mdplab_options> SuiteSparse::UMFPACK NLopt::nlopt_cxx PkgConfig::CLP
          OpenMP::OpenMP_CXX Threads::Threads)

if(MDPLAB_HAVE_PETSC)
  add_subdirectory(mdp/distributed)
endif()
