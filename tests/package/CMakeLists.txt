# A downstream project of the installed mdplab package: what a user's CMakeLists.txt needs.
# check_package.cmake (the ctest "package: ...") installs mdplab into a temporary prefix,
# configures this project against it with the same generator and compiler, builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(mdplab_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mdplab CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mdplab::mdplab mdplab::problems mdplab::lab)
