# `cmake --install build/release --prefix DIR` installs the three libraries, their headers under
# DIR/include/mdp/, the mdplab tool and a CMake package (DIR/lib/cmake/mdplab) so that a
# downstream project can find_package(mdplab CONFIG REQUIRED) and link mdplab::mdplab,
# mdplab::problems and mdplab::lab (docs/package.md). tests/package/ checks it end to end.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MDPLAB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mdplab)

# The headers are installed by folder, so that headers moved or added between the layers are
# picked up without a list to keep: each include root holds only mdp/.
foreach(root lib problems apps/lab)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${root}/mdp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "distributed" EXCLUDE)
endforeach()

set_target_properties(mdplab_problems PROPERTIES EXPORT_NAME problems)
set_target_properties(mdplab_lab PROPERTIES EXPORT_NAME lab)
install(TARGETS mdplab mdplab_problems mdplab_lab EXPORT mdplabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mdplab_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT mdplabTargets NAMESPACE mdplab:: DESTINATION ${MDPLAB_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mdplabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mdplabConfig.cmake INSTALL_DESTINATION ${MDPLAB_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mdplabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mdplabConfig.cmake ${PROJECT_BINARY_DIR}/mdplabConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindUMFPACK.cmake
        DESTINATION ${MDPLAB_INSTALL_CMAKEDIR})
