find_package(Catch2 REQUIRED)
include(CatchCaseTests)  # rockdem_catch_case_tests: one CTest test per TEST_CASE

# Serial unit tests: one executable, every tests/unit/*.cpp.
file(GLOB UNIT_SRC CONFIGURE_DEPENDS unit/*.cpp)
add_executable(unit_tests test_main.cpp ${UNIT_SRC})
target_link_libraries(unit_tests PRIVATE rockdem_scenarios Catch2::Catch2 rockdem_warnings)
target_compile_definitions(unit_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Tests "unit:<case name>".
rockdem_catch_case_tests(unit_tests PREFIX unit PROPERTIES TIMEOUT 300)

# MPI tests: every tests/mpi/*.cpp, each case run at 1, 2 and 3 ranks ("mpi_np2:<case name>").
file(GLOB MPI_SRC CONFIGURE_DEPENDS mpi/*.cpp)
add_executable(mpi_tests test_main_mpi.cpp ${MPI_SRC})
target_link_libraries(mpi_tests PRIVATE rockdem_scenarios Catch2::Catch2 rockdem_warnings)
target_compile_definitions(mpi_tests PRIVATE ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# test_snapshot.cpp reads the snapshot files back with the HDF5 C API.
target_include_directories(mpi_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(mpi_tests PRIVATE ${HDF5_C_LIBRARIES})
set(ROCKDEM_MPIEXEC_FLAGS --oversubscribe --allow-run-as-root)
rockdem_catch_case_tests(mpi_tests PREFIX mpi_np MPI_RANKS 1 2 3 MPI_FLAGS ${ROCKDEM_MPIEXEC_FLAGS}
                         PROPERTIES TIMEOUT 600)

# The command line itself, on the example scenarios (small, fast variants).
add_test(NAME cli_help COMMAND rockdem --help)
add_test(NAME cli_run_help COMMAND rockdem run --help)

# Bad input: documented message and exit code 2.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
add_test(NAME cli_unknown_key COMMAND ${EXPECT} 2 "unknown key 'pack.porosty'.*did you mean 'pack.porosity'" --
         $<TARGET_FILE:rockdem> run ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_unknown_key.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
add_test(NAME cli_negative_radius COMMAND ${EXPECT} 2 "key 'particles.radius_min' = -0.001: must be > 0" --
         $<TARGET_FILE:rockdem> run ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_negative_radius.toml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
add_test(NAME cli_bad_override COMMAND ${EXPECT} 2 "key 'pack.porosity' = 1.5: must be < 1" --
         $<TARGET_FILE:rockdem> run --set pack.porosity=1.5 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
# A packing in [0, L]^3 given to granular_bench, whose box is centred on the z axis: refused
# with the file, the count of balls that do not fit and their extent against the container's.
add_test(NAME cli_packing_outside COMMAND ${EXPECT} 2 "packing_outside\\.txt: 24 of 27 balls do not fit the box container.*the balls span x \\[0, 0\\.01\\].*the container x \\[-0\\.005, 0\\.005\\]" --
         $<TARGET_FILE:rockdem> run ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_packing_outside.toml
         --set bench.packing=${CMAKE_CURRENT_SOURCE_DIR}/cli/packing_outside.txt -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
add_test(NAME cli_missing_file COMMAND ${EXPECT} 2 "does not exist|File does not exist" --
         $<TARGET_FILE:rockdem> run ${CMAKE_CURRENT_SOURCE_DIR}/cli/no_such_file.toml)
# The small example scenario, end to end on 2 ranks: it must converge and write its results.
add_test(NAME example_pack_small_np2
         COMMAND ${EXPECT} 0 "pack: porosity 0\\.[34][0-9]+, coordination [3-6]\\.[0-9]+, mean stress (9[89][0-9]{3}|1\\.0[0-2][0-9]*e\\+05) Pa \\(target 1e\\+05\\), unbalanced ratio [0-9.e+-]+$" --
         ${MPIEXEC_EXECUTABLE} -n 2 ${ROCKDEM_MPIEXEC_FLAGS} $<TARGET_FILE:rockdem> run
         ${PROJECT_SOURCE_DIR}/examples/pack_small.toml -o ${CMAKE_CURRENT_BINARY_DIR}/example_pack_small)
set_tests_properties(example_pack_small_np2 PROPERTIES PROCESSORS 2 TIMEOUT 600)

# Checkpoints and restart through the command line (tests/cli/checkpoint.sh, one case each):
# bit-for-bit restart, other rank counts, SIGTERM/SIGINT -> exit 75, SIGKILL during a write,
# refusal of damaged files and conflicting configurations, `rockdem info` and h5dump.
foreach(case bitwise ranks sigterm_np2 sigterm_np1 sigterm_plain sigkill refuse info)
  add_test(NAME checkpoint_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint.sh ${case} $<TARGET_FILE:rockdem>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_cli
                   ${CMAKE_CURRENT_SOURCE_DIR}/cli/ckpt_tiny.toml)
  set_tests_properties(checkpoint_${case} PROPERTIES PROCESSORS 3 TIMEOUT 300)
endforeach()

# The thermal scenarios end to end (tests/cli/heat.sh): heating with the conductivity test on
# 2 ranks, hot UCS tests, and the unload after heating between fixed walls.
foreach(case heat hot fixed)
  add_test(NAME heat_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/heat.sh ${case} $<TARGET_FILE:rockdem>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(heat_${case} PROPERTIES PROCESSORS 2 TIMEOUT 600)
endforeach()
set_tests_properties(heat_fixed PROPERTIES PROCESSORS 1)

# The lab and heat scenarios stop and resume mid-stage (tests/cli/lab_restart.sh): a run stopped
# by its wall-time budget and restarted until it finishes equals the uninterrupted run bit for
# bit (compression on 2 ranks; hot_compression, heat and calibrate on 1), and a mid-test
# checkpoint continues on another rank count.
foreach(case compression hot heat calibrate ranks)
  add_test(NAME lab_restart_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lab_restart.sh ${case} $<TARGET_FILE:rockdem>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(lab_restart_${case} PROPERTIES PROCESSORS 2 TIMEOUT 600)
endforeach()
set_tests_properties(lab_restart_hot lab_restart_heat lab_restart_calibrate PROPERTIES PROCESSORS 1)

# `rockdem calibrate` on the small specimen (tests/cli/calibrate.sh): the E/UCS stage
# converges to 2.5 %, calibrated.toml holds the result and runs.
add_test(NAME calibrate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate.sh $<TARGET_FILE:rockdem> ${CMAKE_CURRENT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(calibrate PROPERTIES TIMEOUT 400)

# The small UCS test at 1 and 2 ranks (tests/cli/ucs_ranks.sh): the same particle count, and
# bonds, UCS and E equal within the seed scatter (the tolerances are derived in the script).
add_test(NAME ucs_ranks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ucs_ranks.sh $<TARGET_FILE:rockdem> ${MPIEXEC_EXECUTABLE}
                 ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${ROCKDEM_MPIEXEC_FLAGS})
set_tests_properties(ucs_ranks PROPERTIES PROCESSORS 2 TIMEOUT 300)

# The cutting scenario end to end on a tiny cut (tests/cli/cut.sh): outputs and the mean normal
# force at 1 and 2 ranks (agreeing on an elastic block, within the measured seed scatter), the
# force growing with the penetration, force control holding its target, the heated zone of
# reading (c) and the dwell of reading (b) before a cut, and checkpoints: a cut
# stopped by SIGTERM and continued bit for bit, stopped and continued in every stage bit for bit
# (2 ranks), and continued from 2 ranks on 1.
foreach(case ranks penetration force zone dwell restart restart_stages restart_ranks)
  add_test(NAME cut_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cut.sh ${case} $<TARGET_FILE:rockdem> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${ROCKDEM_MPIEXEC_FLAGS})
  set_tests_properties(cut_${case} PROPERTIES TIMEOUT 300)
endforeach()
set_tests_properties(cut_ranks cut_restart_stages cut_restart_ranks PROPERTIES PROCESSORS 2)

# `rockdem gap` end to end on a 260-ball model, 2 seeds at 25 and 300 C (tests/cli/gap.sh): the
# report's numbers are the cases' own, and a second run takes every case from the cache.
add_test(NAME gap_tiny
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gap.sh $<TARGET_FILE:rockdem> ${CMAKE_CURRENT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(gap_tiny PROPERTIES PROCESSORS 2 TIMEOUT 300)
# A bad lab data file: refused with the file, the line, the record and the problem, exit code 2.
add_test(NAME cli_gap_bad_lab COMMAND ${EXPECT} 2 "bad_gap_lab\\.toml:[0-9]+: record 1 \\(ucs@25C\\): quantity 'E_GPa' = -26\\.6: a modulus must be > 0" --
         $<TARGET_FILE:rockdem> gap ${CMAKE_CURRENT_SOURCE_DIR}/cli/gap_tiny.toml --set gap.lab=bad_gap_lab.toml
         -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out)

# The C++ sources follow .clang-format (tools/format.sh --check, clang-format 14; tools/test.sh
# installs it). -DROCKDEM_FORMAT_CHECK=OFF where no clang-format 14 is at hand.
option(ROCKDEM_FORMAT_CHECK "Test that the C++ sources follow .clang-format" ON)
if(ROCKDEM_FORMAT_CHECK)
  add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
endif()

# docs/configuration.md is generated from the keys the code reads (tools/config_reference.py):
# a key added, removed or given another default without regenerating the page fails here.
add_test(NAME docs_configuration_fresh
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/config_reference.py --check)
