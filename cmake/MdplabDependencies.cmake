# Every dependency comes from Debian 12 packages (see scripts/install-deps.sh); nothing is
# vendored or fetched at build time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(fmt 9 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Two configs are both called NLopt; the C++ one lives in cmake/nlopt_cxx.
find_package(NLopt 2.7 CONFIG REQUIRED
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)

# SuiteSparse 5.12 ships no CMake config and no pkg-config file: cmake/FindUMFPACK.cmake.
find_package(UMFPACK MODULE REQUIRED)

# COIN-OR Clp: pkg-config only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
