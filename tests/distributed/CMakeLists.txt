# The distributed backend's tests, through mpiexec on 1, 2 and 3 ranks (--oversubscribe: 3 ranks
# on 2 cores). Only where the backend is built (never in the asan preset, which turns it off:
# CI time, and the leaks MPI itself reports). Each test is one mpiexec launch running every
# case, since Open MPI's start-up under oversubscription is the slow part.
add_executable(mdplab_distributed_tests distributed_tests.cpp)
target_link_libraries(mdplab_distributed_tests PRIVATE mdplab_distributed mdplab_problems
                                                       mdplab_options Catch2::Catch2)
set(MDPLAB_MPI_ENVIRONMENT OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                           OMPI_MCA_rmaps_base_oversubscribe=1)
foreach(ranks 1 2 3)
  set(name "distributed: serial agreement on ${ranks} rank(s)")
  add_test(NAME ${name}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                   $<TARGET_FILE:mdplab_distributed_tests>)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${MDPLAB_MPI_ENVIRONMENT}" TIMEOUT 120
                                          LABELS mpi PROCESSORS ${ranks})
endforeach()

# The tool itself under mpiexec: rank 0's JSON, the binary format read in parallel, and every
# failure ending in one error line and a non-zero exit (tests/distributed/cli_checks.sh).
add_test(NAME "distributed: mdplab --backend petsc output and failures under mpiexec"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh $<TARGET_FILE:mdplab_app>
                 ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
set_tests_properties("distributed: mdplab --backend petsc output and failures under mpiexec"
                     PROPERTIES ENVIRONMENT "${MDPLAB_MPI_ENVIRONMENT}" TIMEOUT 300 LABELS mpi
                                PROCESSORS 3)
