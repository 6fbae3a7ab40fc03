# The package test (cmake -P): installs the build tree into a fresh prefix, configures the
# consumer project beside this file against it with the same generator and compiler, builds it
# and runs it. Variables: BUILD_DIR (the mdplab build), WORK_DIR (scratch folder, emptied),
# GENERATOR, CXX_COMPILER, BUILD_TYPE.
foreach(var BUILD_DIR WORK_DIR GENERATOR CXX_COMPILER BUILD_TYPE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_package.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer ${WORK_DIR}/consumer)
file(REMOVE_RECURSE ${WORK_DIR})

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/mdp/model/builder.hpp include/mdp/problems/registry.hpp
          include/mdp/lab/format.hpp lib/cmake/mdplab/mdplabConfig.cmake
          lib/cmake/mdplab/mdplabConfigVersion.cmake bin/mdplab)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()

# Only the prefix may provide mdplab: the build tree is not on the search path.
run("configure the consumer" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${consumer}
    -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("build the consumer" ${CMAKE_COMMAND} --build ${consumer})
run("run the consumer" ${consumer}/consumer)
message("${last_output}")
run("run the installed mdplab" ${prefix}/bin/mdplab --version)
