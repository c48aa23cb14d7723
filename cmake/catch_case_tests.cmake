# Run as `cmake -D PARAMS=<file> -P catch_case_tests.cmake` after a Catch2 test executable is
# linked (see CatchCaseTests.cmake): lists its cases and writes one add_test per case (and per
# rank count) into CTEST_FILE, which CTest includes.
include(${PARAMS})

# Listing must not fail on what a sanitizer build reports at exit (MPI's allocations).
set(ENV{ASAN_OPTIONS} "detect_leaks=0")
execute_process(COMMAND ${TEST_EXECUTABLE} --list-test-names-only
                OUTPUT_VARIABLE listing ERROR_VARIABLE listing_err RESULT_VARIABLE rc
                WORKING_DIRECTORY ${TEST_WORKING_DIR})
# Catch2 returns the number of cases listed: a signal or a message is a failure, a count is not.
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "listing the cases of ${TEST_EXECUTABLE} failed (${rc}):\n${listing}${listing_err}")
endif()

# A CMake bracket argument that holds any text, whatever brackets it contains.
function(bracket out text)
  set(eq "=")
  while(text MATCHES "\\]${eq}\\]")
    string(APPEND eq "=")
  endwhile()
  set(${out} "[${eq}[${text}]${eq}]" PARENT_SCOPE)
endfunction()

set(props "")
foreach(p IN LISTS TEST_PROPERTIES)
  bracket(pa "${p}")
  string(APPEND props " ${pa}")
endforeach()
set(flags "")
foreach(f IN LISTS MPI_FLAGS)
  bracket(fa "${f}")
  string(APPEND flags " ${fa}")
endforeach()
bracket(mpiexec "${MPIEXEC}")
bracket(exe_arg "${TEST_EXECUTABLE}")

# The names are walked line by line, not as a CMake list: '[' and ';' in a name would split or
# join list elements.
set(script "")
set(count 0)
string(APPEND listing "\n")
while(NOT listing STREQUAL "")
  string(FIND "${listing}" "\n" eol)
  string(SUBSTRING "${listing}" 0 ${eol} name)
  math(EXPR next "${eol} + 1")
  string(SUBSTRING "${listing}" ${next} -1 listing)
  string(REGEX REPLACE "\r$" "" name "${name}")
  if(name STREQUAL "")
    continue()
  endif()
  # Catch2 quotes names that start with '#' in its listing.
  if(name MATCHES "^\"(#.*)\"$")
    set(name "${CMAKE_MATCH_1}")
  endif()
  # As a test spec the name must match only itself: escape what Catch2 reads as syntax (the
  # escape character, the separator, tags, quotes; a leading '~' negates, a leading '-' makes
  # an option of it, e.g. the case "--set overrides ...").
  set(spec "${name}")
  foreach(c "\\" "," "[" "]" "\"")
    string(REPLACE "${c}" "\\${c}" spec "${spec}")
  endforeach()
  string(SUBSTRING "${spec}" 0 1 first)
  if(first STREQUAL "~" OR first STREQUAL "-")
    set(spec "\\${spec}")
  endif()
  bracket(spec_arg "${spec}")
  # --warn NoTests: a spec that matches no case fails instead of passing with nothing run.
  set(catch_args "${exe_arg} ${spec_arg} --warn NoTests")
  if(MPI_RANKS)
    foreach(np IN LISTS MPI_RANKS)
      bracket(test_name "${TEST_PREFIX}${np}:${name}")
      string(APPEND script "add_test(${test_name} ${mpiexec} ${MPIEXEC_NUMPROC_FLAG} ${np}${flags} ${catch_args})\n"
                           "set_tests_properties(${test_name} PROPERTIES PROCESSORS ${np}${props})\n")
    endforeach()
  else()
    bracket(test_name "${TEST_PREFIX}:${name}")
    string(APPEND script "add_test(${test_name} ${catch_args})\n")
    if(TEST_PROPERTIES)
      string(APPEND script "set_tests_properties(${test_name} PROPERTIES${props})\n")
    endif()
  endif()
  math(EXPR count "${count} + 1")
endwhile()
if(count EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} lists no test cases")
endif()
file(WRITE ${CTEST_FILE}.tmp "${script}")
file(RENAME ${CTEST_FILE}.tmp ${CTEST_FILE})
