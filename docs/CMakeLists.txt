# `cmake --build build/release --target docs` writes Doxygen HTML to build/release/docs/html.
find_package(Doxygen COMPONENTS dot)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME "mdplab")
  set(DOXYGEN_PROJECT_BRIEF "Finite MDPs: exact solvers and model-free learners")
  set(DOXYGEN_GENERATE_HTML YES)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_HAVE_DOT YES)
  set(DOXYGEN_EXTRACT_ALL NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED YES)
  set(DOXYGEN_WARN_LOGFILE ${CMAKE_CURRENT_BINARY_DIR}/doxygen-warnings.txt)
  set(DOXYGEN_STRIP_FROM_INC_PATH ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/problems
                                ${PROJECT_SOURCE_DIR}/apps/lab)
  set(DOXYGEN_FILE_PATTERNS *.hpp *.md)
  set(DOXYGEN_EXCLUDE_PATTERNS */detail/*)
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/index.md)
  set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  doxygen_add_docs(docs ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/problems ${PROJECT_SOURCE_DIR}/apps/lab
                   ${PROJECT_SOURCE_DIR}/docs COMMENT "Doxygen HTML in ${CMAKE_CURRENT_BINARY_DIR}/html")
else()
  message(STATUS "Doxygen not found: the docs target is not available")
endif()

# Every public name of lib/ and problems/ must be documented: this test runs Doxygen and fails
# on any warning (an undocumented member, a broken reference). The sanitizer build leaves it to
# the Release suite: Doxygen reads the sources, it runs none of mdplab's code.
if(DOXYGEN_FOUND AND MDPLAB_BUILD_TESTS AND NOT MDPLAB_SANITIZE)
  add_test(NAME "docs: doxygen has no warnings"
           COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE}
                   -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile.docs
                   -DWARNINGS=${CMAKE_CURRENT_BINARY_DIR}/doxygen-warnings.txt
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doxygen.cmake
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
