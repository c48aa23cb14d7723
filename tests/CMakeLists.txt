find_package(Catch2 REQUIRED)

# Serial unit tests: one executable, every tests/unit/*.cpp.
file(GLOB UNIT_SRC CONFIGURE_DEPENDS unit/*.cpp)
add_executable(unit_tests test_main.cpp ${UNIT_SRC})
target_link_libraries(unit_tests PRIVATE rockdem_scenarios Catch2::Catch2 rockdem_warnings)
target_compile_definitions(unit_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME unit COMMAND unit_tests)
set_tests_properties(unit PROPERTIES TIMEOUT 600)

# MPI tests: every tests/mpi/*.cpp, run at 1, 2 and 3 ranks.
file(GLOB MPI_SRC CONFIGURE_DEPENDS mpi/*.cpp)
add_executable(mpi_tests test_main_mpi.cpp ${MPI_SRC})
target_link_libraries(mpi_tests PRIVATE rockdem_scenarios Catch2::Catch2 rockdem_warnings)
target_compile_definitions(mpi_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(ROCKDEM_MPIEXEC_FLAGS --oversubscribe --allow-run-as-root)
foreach(np 1 2 3)
  add_test(NAME mpi_np${np}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${ROCKDEM_MPIEXEC_FLAGS}
                   $<TARGET_FILE:mpi_tests>)
  set_tests_properties(mpi_np${np} PROPERTIES TIMEOUT 900 PROCESSORS ${np})
endforeach()

# The command line itself, on the example scenarios (small, fast variants).
add_test(NAME cli_help COMMAND rockdem --help)
add_test(NAME cli_run_help COMMAND rockdem run --help)
