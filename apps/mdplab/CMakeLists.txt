# The mdplab command-line tool: flags, dispatch, output formats, pager and exit codes, one
# source file per subcommand. What it prints is computed and formatted by mdplab::lab.
file(GLOB MDPLAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MDPLAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(mdplab_cli STATIC ${MDPLAB_APP_SOURCES})
target_include_directories(mdplab_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mdplab_cli PUBLIC MDPLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(mdplab_cli PUBLIC mdplab mdplab_problems mdplab_lab CLI11::CLI11
                                        nlohmann_json::nlohmann_json fmt::fmt OpenMP::OpenMP_CXX
                                 PRIVATE mdplab_options)
if(TARGET mdplab_distributed)
  target_link_libraries(mdplab_cli PUBLIC mdplab_distributed)
endif()
# cli.hpp brings CLI11 and json into almost every file here: parse them (and fmt) once.
target_precompile_headers(mdplab_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/format.h>
                                             <string> <vector>)

add_executable(mdplab_app main.cpp)
set_target_properties(mdplab_app PROPERTIES OUTPUT_NAME mdplab
                                            RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(mdplab_app PRIVATE mdplab_cli mdplab_options)
target_precompile_headers(mdplab_app REUSE_FROM mdplab_cli)
