# The distributed backend (target mdplab::distributed, namespace mdp::distributed): the certified
# solvers of lib/mdp/solve on PETSc matrices and vectors over MPI. Built only when PETSc and MPI
# are found (MDPLAB_WITH_PETSC); the core library never sees either.
file(GLOB MDPLAB_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mdplab_distributed STATIC ${MDPLAB_DISTRIBUTED_SOURCES})
add_library(mdplab::distributed ALIAS mdplab_distributed)
target_link_libraries(mdplab_distributed PUBLIC mdplab
                                         PRIVATE mdplab_options PkgConfig::PETSC MPI::MPI_C)
target_compile_definitions(mdplab_distributed PUBLIC MDPLAB_HAVE_PETSC=1
                           # the C API only: no MPI C++ bindings (and no libmpi_cxx)
                           PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
