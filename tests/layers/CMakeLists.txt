# The layer test: every #include of lib/, problems/ and apps/ against allowed_edges.txt.
add_executable(mdplab_check_layers check_layers.cpp)
target_link_libraries(mdplab_check_layers PRIVATE mdplab_options)
add_test(NAME "layers: every include follows allowed_edges.txt"
         COMMAND mdplab_check_layers ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/allowed_edges.txt)
# The checker must be able to fail: a tree with a core file including the problem library.
set(MDPLAB_LAYER_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/bad-tree)
file(WRITE ${MDPLAB_LAYER_FIXTURE}/lib/mdp/solve/bad.cpp "#include \"mdp/problems/p.hpp\"\n")
file(WRITE ${MDPLAB_LAYER_FIXTURE}/problems/mdp/problems/p.hpp "#include <CLI/CLI.hpp>\n")
add_test(NAME "layers: a core file including a problem fails"
         COMMAND mdplab_check_layers ${MDPLAB_LAYER_FIXTURE} ${CMAKE_CURRENT_SOURCE_DIR}/allowed_edges.txt)
set_tests_properties("layers: a core file including a problem fails" PROPERTIES WILL_FAIL TRUE)
