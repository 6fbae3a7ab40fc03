# The mdplab command-line tool: one executable, one source file per subcommand. Everything but
# main.cpp is a static library so that tests (tests/apps/) can check the app-level pieces
# (rendering, plots, reports) directly.
file(GLOB MDPLAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdplab/*.cpp)
list(REMOVE_ITEM MDPLAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mdplab/main.cpp)
add_library(mdplab_cli STATIC ${MDPLAB_APP_SOURCES})
target_include_directories(mdplab_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mdplab)
target_compile_definitions(mdplab_cli PUBLIC MDPLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(mdplab_cli PUBLIC mdplab mdplab_problems mdplab_classic CLI11::CLI11
                                        nlohmann_json::nlohmann_json fmt::fmt OpenMP::OpenMP_CXX
                                 PRIVATE mdplab_options)

add_executable(mdplab_app mdplab/main.cpp)
set_target_properties(mdplab_app PROPERTIES OUTPUT_NAME mdplab
                                            RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(mdplab_app PRIVATE mdplab_cli mdplab_options)
