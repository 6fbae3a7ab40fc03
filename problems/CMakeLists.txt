# The problem library: each problem builds an mdp::Mdp and registers itself by name.
file(GLOB_RECURSE MDPLAB_PROBLEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mdplab_problems ${MDPLAB_PROBLEM_SOURCES})
target_include_directories(mdplab_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# OpenMP: the random generator fills its blocks of states in parallel, the pendulum samples its
# model and flies its policies in parallel.
target_link_libraries(mdplab_problems PUBLIC mdplab PRIVATE mdplab_options OpenMP::OpenMP_CXX)
