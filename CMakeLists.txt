cmake_minimum_required(VERSION 3.25)
project(mdplab VERSION 0.1.0 DESCRIPTION "Finite Markov decision processes: exact solvers and model-free learners"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MDPLAB_BUILD_TESTS "Build the Catch2 test suite" ON)
option(MDPLAB_BUILD_BENCH "Build the Google Benchmark suite (bench/)" ON)
option(MDPLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Unity builds compile each target's sources in batches of CMAKE_UNITY_BUILD_BATCH_SIZE (32):
# the headers (the standard library, Eigen, Catch2, CLI11, json) are parsed and their templates
# instantiated once per batch instead of once per file, which roughly halves a fresh build.
# Measured on the sanitizer build, fresh, 2 cores: 471 s at CMake's default of 8 files a batch,
# 437 s at 16, 402 s at 32, still on both cores (1.97 of 2 busy). A batch never mixes files
# that clash (cmake/MdplabUnity.cmake), and every target also compiles as one batch. An edit
# recompiles its whole batch; -DCMAKE_UNITY_BUILD_BATCH_SIZE=8 (or -DCMAKE_UNITY_BUILD=OFF, file
# by file) suits a long edit-compile session better (docs/reliability.md, "Build time").
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 32)
endif()
# The real model files kept beside the repository (../shared/data); tests skip with a message
# when the folder is absent.
set(MDPLAB_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared Cassandra model files used by some tests")

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MdplabDependencies)
include(MdplabWarnings)

add_subdirectory(lib)
add_subdirectory(problems)
add_subdirectory(apps)
include(MdplabInstall)

if(MDPLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MDPLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(docs)

include(MdplabUnity)
foreach(target mdplab mdplab_problems mdplab_lab mdplab_cli mdplab_tests mdplab_cli_tests
               mdplab_lab_tests mdplab_bench)
  if(TARGET ${target})
    mdplab_unity_skips(${target})
  endif()
endforeach()
