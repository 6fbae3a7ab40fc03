# The studies and teaching layer (target mdplab::lab, namespace mdp::lab): the classic Sutton &
# Barto experiments, the compare studies, the pendulum and cart-pole studies, the tour, the
# walkthrough narrations and the renderers (text tables, grids, SVG, HTML). It returns documents
# and data; it never prints and never sees the command line. Included as <mdp/lab/NAME.hpp>.
file(GLOB_RECURSE MDPLAB_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdp/lab/*.cpp)
add_library(mdplab_lab ${MDPLAB_LAB_SOURCES})
add_library(mdplab::lab ALIAS mdplab_lab)
target_include_directories(mdplab_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mdplab_lab PUBLIC mdplab mdplab_problems nlohmann_json::nlohmann_json
                                 PRIVATE mdplab_options fmt::fmt OpenMP::OpenMP_CXX)
# The HTML reports name the version that made them.
target_compile_definitions(mdplab_lab PRIVATE MDPLAB_VERSION="${PROJECT_VERSION}")
