# The problem library (target mdplab::problems, namespace mdp::problems): each problem builds an
# mdp::Mdp or simulates an environment, and registers its name and parameters. Included as
# <mdp/problems/NAME.hpp>; it uses only the core library.
file(GLOB MDPLAB_PROBLEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdp/problems/*.cpp)
add_library(mdplab_problems ${MDPLAB_PROBLEM_SOURCES})
add_library(mdplab::problems ALIAS mdplab_problems)
target_include_directories(mdplab_problems PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OpenMP: the random generator fills its blocks of states in parallel, the pendulum samples its
# model and flies its policies in parallel.
target_link_libraries(mdplab_problems PUBLIC mdplab
                                      PRIVATE $<BUILD_INTERFACE:mdplab_options> OpenMP::OpenMP_CXX)
