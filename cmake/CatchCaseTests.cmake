# One CTest test per Catch2 TEST_CASE, optionally under mpiexec at several rank counts.
#
#   rockdem_catch_case_tests(<target> PREFIX <prefix>
#                            [MPI_RANKS <n>...] [MPI_FLAGS <flag>...] [PROPERTIES <name> <value>...])
#
# Without MPI_RANKS each case becomes the test "<prefix>:<case name>" running
# `<target> <case>`. With MPI_RANKS each case becomes "<prefix><n>:<case name>" for every n,
# running `mpiexec -n <n> <MPI_FLAGS> <target> <case>` with PROCESSORS n.
#
# The case list is read from the built executable (--list-test-names-only) after every link, so
# a new TEST_CASE needs no re-configure. Catch's own catch_discover_tests (Catch2 2.13) cannot
# put a launcher with a per-test rank count in front of the executable, hence this module.
# Until the executable is built, a placeholder test "<prefix>_NOT_BUILT" fails in its place.

set(ROCKDEM_CATCH_CASE_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/catch_case_tests.cmake)

function(rockdem_catch_case_tests target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "PREFIX" "MPI_RANKS;MPI_FLAGS;PROPERTIES")
  if(NOT arg_PREFIX)
    message(FATAL_ERROR "rockdem_catch_case_tests(${target}): PREFIX is required")
  endif()
  set(params ${CMAKE_CURRENT_BINARY_DIR}/${target}_case_params.cmake)
  set(tests_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_case_tests.cmake)
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_case_include.cmake)
  # The parameters go through a file, not the command line, so lists and odd characters in
  # flags need no shell quoting.
  file(GENERATE OUTPUT ${params} CONTENT
"set(TEST_EXECUTABLE [==[$<TARGET_FILE:${target}>]==])
set(TEST_PREFIX [==[${arg_PREFIX}]==])
set(TEST_WORKING_DIR [==[${CMAKE_CURRENT_BINARY_DIR}]==])
set(MPI_RANKS [==[${arg_MPI_RANKS}]==])
set(MPIEXEC [==[${MPIEXEC_EXECUTABLE}]==])
set(MPIEXEC_NUMPROC_FLAG [==[${MPIEXEC_NUMPROC_FLAG}]==])
set(MPI_FLAGS [==[${arg_MPI_FLAGS}]==])
set(TEST_PROPERTIES [==[${arg_PROPERTIES}]==])
set(CTEST_FILE [==[${tests_file}]==])
")
  add_custom_command(TARGET ${target} POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -D PARAMS=${params} -P ${ROCKDEM_CATCH_CASE_SCRIPT}
                     BYPRODUCTS ${tests_file}
                     COMMENT "Listing the Catch2 cases of ${target} for CTest" VERBATIM)
  file(WRITE ${include_file}
"if(EXISTS [==[${tests_file}]==])
  include([==[${tests_file}]==])
else()
  add_test([==[${arg_PREFIX}_NOT_BUILT]==] [==[${CMAKE_COMMAND}]==] -E echo [==[${target} is not built]==])
  set_tests_properties([==[${arg_PREFIX}_NOT_BUILT]==] PROPERTIES FAIL_REGULAR_EXPRESSION [==[not built]==])
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()
