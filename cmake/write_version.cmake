# Writes generated/rockdem_version.hpp from version.hpp.in with the source tree's current
# `git describe`, at every build (not only at configure time: an incremental build must not
# stamp its outputs with the revision of the day CMake last ran). configure_file leaves the
# header untouched when the text is the same, so nothing recompiles without a change.
# Inputs: SRC (source dir), OUT (header path), PROJECT_VERSION.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE ROCKDEM_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROCKDEM_GIT)
  set(ROCKDEM_GIT "unknown")
endif()
configure_file(${SRC}/cmake/version.hpp.in ${OUT} @ONLY)
