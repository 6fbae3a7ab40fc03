# The library: one folder per layer under mdp/ (see ../shared/DESIGN.md); headers beside sources.
file(GLOB_RECURSE MDPLAB_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdp/*.cpp)
# The classic experiments reproduce the book's figures on the book's problems, so they sit above
# the problem library: they are a library of their own (mdplab_classic, below), not part of mdplab.
list(FILTER MDPLAB_LIB_SOURCES EXCLUDE REGEX "/mdp/experiment/classic/")
add_library(mdplab ${MDPLAB_LIB_SOURCES})
add_library(mdplab::mdplab ALIAS mdplab)
target_include_directories(mdplab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mdplab
  PUBLIC Eigen3::Eigen
  PRIVATE mdplab_options SuiteSparse::UMFPACK NLopt::nlopt_cxx PkgConfig::CLP OpenMP::OpenMP_CXX
          Threads::Threads)

# Sutton & Barto's classic experiments (mdp/experiment/classic/): learners and solvers on the
# problems of problems/, each checked against the book's published numbers.
file(GLOB MDPLAB_CLASSIC_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/mdp/experiment/classic/*.cpp)
add_library(mdplab_classic ${MDPLAB_CLASSIC_SOURCES})
target_link_libraries(mdplab_classic PUBLIC mdplab mdplab_problems PRIVATE mdplab_options)
