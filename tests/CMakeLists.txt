# Catch2 is parsed once per target (precompiled header) and the files are compiled in unity
# batches (CMAKE_UNITY_BUILD, see the top CMakeLists.txt).
# One Catch2 executable for the library and problem tests (each TEST_CASE becomes a CTest test),
# and one for the command-line tests, which run the real mdplab binary.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# GCC 12 reports "pointer overflow" -Warray-bounds on `"c" + std::to_string(i)` once a test's
# helper is inlined into Catch2's test function (GCC PR105651, fixed in 13; the same family as
# the -Wstringop-overflow / -Wrestrict ones in cmake/MdplabWarnings.cmake). The tests build names
# this way everywhere; the library keeps the warning, and the sanitizer suite checks bounds.
add_compile_options(
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-array-bounds>)

file(GLOB_RECURSE MDPLAB_UNIT_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/solve/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/env/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/learn/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/experiment/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/problems/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sysid/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/approx/*.cpp)
add_executable(mdplab_tests ${MDPLAB_UNIT_TEST_SOURCES})
target_include_directories(mdplab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mdplab_tests PRIVATE
  MDPLAB_SHARED_DATA_DIR="${MDPLAB_SHARED_DATA_DIR}"
  MDPLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MDPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mdplab_tests PRIVATE mdplab mdplab_problems mdplab_options
                                           Catch2::Catch2WithMain OpenMP::OpenMP_CXX)
target_precompile_headers(mdplab_tests PRIVATE <catch2/catch.hpp> <cmath> <string> <vector>)
catch_discover_tests(mdplab_tests TEST_PREFIX "unit: ")

file(GLOB MDPLAB_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mdplab_cli_tests ${MDPLAB_CLI_TEST_SOURCES})
target_include_directories(mdplab_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mdplab_cli_tests PRIVATE
  MDPLAB_EXE="$<TARGET_FILE:mdplab_app>"
  MDPLAB_SHARED_DATA_DIR="${MDPLAB_SHARED_DATA_DIR}"
  MDPLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MDPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mdplab_cli_tests PRIVATE mdplab_options nlohmann_json::nlohmann_json
                                               Catch2::Catch2WithMain)
add_dependencies(mdplab_cli_tests mdplab_app)
target_precompile_headers(mdplab_cli_tests PRIVATE <catch2/catch.hpp> <nlohmann/json.hpp> <string>
                                                   <vector>)
catch_discover_tests(mdplab_cli_tests TEST_PREFIX "cli: ")

# The studies and teaching layer (experiments, studies, renderers, reports, walkthroughs, the
# tour), linked against mdplab::lab alone: everything the CLI prints is reachable without it.
file(GLOB MDPLAB_LAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lab/*.cpp)
add_executable(mdplab_lab_tests ${MDPLAB_LAB_TEST_SOURCES})
target_include_directories(mdplab_lab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mdplab_lab_tests PRIVATE
  MDPLAB_SHARED_DATA_DIR="${MDPLAB_SHARED_DATA_DIR}"
  MDPLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MDPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mdplab_lab_tests PRIVATE mdplab::lab mdplab_options Catch2::Catch2WithMain)
target_precompile_headers(mdplab_lab_tests PRIVATE <catch2/catch.hpp> <string> <vector>)
catch_discover_tests(mdplab_lab_tests TEST_PREFIX "lab: ")
# Under the sanitizers the two harnesses compile at -O0 (cmake/MdplabWarnings.cmake): the code
# they test is the mdplab binary and mdplab::lab, which keep -O1.
set_target_properties(mdplab_cli_tests mdplab_lab_tests PROPERTIES MDPLAB_SANITIZE_O0 ON)
add_subdirectory(layers)
if(MDPLAB_HAVE_PETSC)
  add_subdirectory(distributed)
endif()

# COST (here and on the browser and package tests below): `ctest -j` starts the costliest tests
# first. A fresh clone has no timing history, so without it these long tests, registered last,
# would start last and leave one core idle at the end of the suite.
# The Python module (apps/python): one ctest runs the unittest discovery of tests/python/ with
# the build tree's package on PYTHONPATH; the learner tests run the real mdplab binary.
if(TARGET mdplab_python)
  add_test(NAME "python: unittest discover tests/python"
           COMMAND ${MDPLAB_PYTHON_EXECUTABLE} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/python
                   -p "test_*.py")
  set_tests_properties("python: unittest discover tests/python" PROPERTIES TIMEOUT 300 COST 10
    ENVIRONMENT "PYTHONPATH=${MDPLAB_PYTHON_DIR};MDPLAB_EXE=$<TARGET_FILE:mdplab_app>;MDPLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# The CMake package: install into a scratch prefix, build tests/package/ against it, run it.
# Not in the sanitizer build: it checks the install and the package config, no sanitized code
# (and the consumer would need the sanitizer flags that mdplab_options keeps private).
if(NOT MDPLAB_SANITIZE)
  add_test(NAME "package: find_package(mdplab) from an install, built and run"
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_package.cmake)
  set_tests_properties("package: find_package(mdplab) from an install, built and run"
                       PROPERTIES COST 10)
endif()

# The walkthrough pages in a real headless browser (Debian's chromium, chromium-driver and
# python3-selenium): one browser session for every page; skipped (exit 77) when they are absent.
# Screenshots of each page at a middle step land in the build tree for a person to look at.
# Not in the sanitizer build: it checks what the browser shows against the JSON trace, and the
# page builder it exercises is run under the sanitizers by the lab and CLI walkthrough tests.
if(NOT MDPLAB_SANITIZE)
  add_test(NAME "browser: walkthrough pages step through in headless Chromium"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_walkthrough_pages.py
                   $<TARGET_FILE:mdplab_app> ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties("browser: walkthrough pages step through in headless Chromium"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser COST 30)
endif()

# mdplab play reads moves from stdin: a scripted game (an invalid word, then every cell in
# order, so taken cells are refused and asked again) must end with a result, and end of input
# (Ctrl-D) must leave the game cleanly.
add_test(NAME "cli: mdplab play tic-tac-toe, a scripted game through stdin"
         COMMAND sh -c "printf 'hello\\n1\\n2\\n3\\n4\\n5\\n6\\n7\\n8\\n9\\n' | $<TARGET_FILE:mdplab_app> play tic-tac-toe --against random --seed 3 --format json")
set_tests_properties("cli: mdplab play tic-tac-toe, a scripted game through stdin" PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"result\": \"(human|computer|draw)\"")
add_test(NAME "cli: mdplab play tic-tac-toe, Ctrl-D quits"
         COMMAND sh -c "printf '5\\n' | $<TARGET_FILE:mdplab_app> play tic-tac-toe --as x")
set_tests_properties("cli: mdplab play tic-tac-toe, Ctrl-D quits" PROPERTIES
                     PASS_REGULAR_EXPRESSION "Game abandoned")
