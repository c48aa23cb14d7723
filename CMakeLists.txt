cmake_minimum_required(VERSION 3.22)
project(rockdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -fno-math-errno lets sqrt compile to one instruction; it changes no result.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno")

option(ROCKDEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ROCKDEM_NATIVE "Tune for the build machine (-march=native)" OFF)
option(ROCKDEM_TESTS "Build the test suite" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(MPI REQUIRED COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "rockdem needs a parallel (MPI) HDF5: apt-get install libhdf5-openmpi-dev")
endif()
find_package(METIS REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 checksums of checkpoint datasets
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # run.json, summary.json, bench.json

add_library(rockdem_warnings INTERFACE)
target_compile_options(rockdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
if(ROCKDEM_SANITIZE)
  target_compile_options(rockdem_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(rockdem_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(ROCKDEM_NATIVE)
  target_compile_options(rockdem_warnings INTERFACE -march=native)
endif()

# Version string baked into every output file, refreshed at every build (cmake/write_version.cmake).
set(ROCKDEM_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/rockdem_version.hpp)
set(ROCKDEM_WRITE_VERSION ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${ROCKDEM_VERSION_HEADER}
    -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_version.cmake)
execute_process(COMMAND ${ROCKDEM_WRITE_VERSION})
add_custom_target(rockdem_version COMMAND ${ROCKDEM_WRITE_VERSION} BYPRODUCTS ${ROCKDEM_VERSION_HEADER}
                  COMMENT "git revision for the outputs")

# core/: physics on rank-local arrays. No MPI, no HDF5.
file(GLOB ROCKDEM_CORE_SRC CONFIGURE_DEPENDS core/*.cpp)
add_library(rockdem_core STATIC ${ROCKDEM_CORE_SRC})
target_include_directories(rockdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rockdem_core PUBLIC Eigen3::Eigen fmt::fmt PRIVATE rockdem_warnings)

# parallel/: decomposition (METIS), halos, migration, reductions.
file(GLOB ROCKDEM_PARALLEL_SRC CONFIGURE_DEPENDS parallel/*.cpp)
add_library(rockdem_parallel STATIC ${ROCKDEM_PARALLEL_SRC})
target_link_libraries(rockdem_parallel PUBLIC rockdem_core MPI::MPI_C PRIVATE METIS::METIS rockdem_warnings)
# Use the C API only: keep the deprecated MPI C++ bindings out of every translation unit.
target_compile_definitions(rockdem_parallel PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

# io/: configuration, logging, CSV, HDF5/XDMF.
file(GLOB_RECURSE ROCKDEM_IO_SRC CONFIGURE_DEPENDS io/*.cpp)
add_library(rockdem_io STATIC ${ROCKDEM_IO_SRC})
target_include_directories(rockdem_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(rockdem_io PUBLIC rockdem_parallel tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB rockdem_warnings)

# scenarios/: the experiments (one file each) and the command line; scenarios/blocks/: what they are
# built from (specimen, genesis, lab tests, furnace, config readers).
file(GLOB_RECURSE ROCKDEM_SCEN_SRC CONFIGURE_DEPENDS scenarios/*.cpp)
list(REMOVE_ITEM ROCKDEM_SCEN_SRC ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/main.cpp)
add_library(rockdem_scenarios STATIC ${ROCKDEM_SCEN_SRC})
target_link_libraries(rockdem_scenarios PUBLIC rockdem_io PRIVATE rockdem_warnings)

add_executable(rockdem scenarios/main.cpp)
target_link_libraries(rockdem PRIVATE rockdem_scenarios CLI11::CLI11 rockdem_warnings)
add_dependencies(rockdem_io rockdem_version)
add_dependencies(rockdem rockdem_version)

# ---- Run-time files: plot scripts and reference data ------------------------------------------
# rockdem finds them relative to its own executable: <exe dir>/share/rockdem/ in the build tree
# (build/rockdem), <exe dir>/../share/rockdem/ when installed (bin/rockdem). Both layouts are fixed
# paths, not GNUInstallDirs variables, because the program computes them.
set(ROCKDEM_SHARE_SUBDIR share/rockdem)
file(GLOB ROCKDEM_PLOT_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_*.py)
# data/*.toml: tables of the published study, read at run time (the folder may be empty or absent).
file(GLOB ROCKDEM_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/*.toml)

# Copies files into build/share/rockdem/<kind>/ at build time; appends the copies to `outputs`.
function(rockdem_copy_to_build_share kind outputs)
  set(dest_dir ${CMAKE_BINARY_DIR}/${ROCKDEM_SHARE_SUBDIR}/${kind})
  file(MAKE_DIRECTORY ${dest_dir})
  set(copies ${${outputs}})
  foreach(src IN LISTS ARGN)
    get_filename_component(name ${src} NAME)
    add_custom_command(OUTPUT ${dest_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dest_dir}/${name}
                       DEPENDS ${src} VERBATIM)
    list(APPEND copies ${dest_dir}/${name})
  endforeach()
  set(${outputs} ${copies} PARENT_SCOPE)
endfunction()
set(ROCKDEM_RUNTIME_COPIES "")
rockdem_copy_to_build_share(plots ROCKDEM_RUNTIME_COPIES ${ROCKDEM_PLOT_SCRIPTS})
rockdem_copy_to_build_share(data ROCKDEM_RUNTIME_COPIES ${ROCKDEM_DATA_FILES})
add_custom_target(rockdem_runtime_files DEPENDS ${ROCKDEM_RUNTIME_COPIES}
                  COMMENT "plot scripts and data beside build/rockdem")
add_dependencies(rockdem rockdem_runtime_files)

# ---- Install: bin/rockdem, share/rockdem/{plots,data,examples} ---------------------------------
install(TARGETS rockdem RUNTIME DESTINATION bin)
install(PROGRAMS ${ROCKDEM_PLOT_SCRIPTS} DESTINATION ${ROCKDEM_SHARE_SUBDIR}/plots)
if(ROCKDEM_DATA_FILES)
  install(FILES ${ROCKDEM_DATA_FILES} DESTINATION ${ROCKDEM_SHARE_SUBDIR}/data)
endif()
install(DIRECTORY examples/ DESTINATION ${ROCKDEM_SHARE_SUBDIR}/examples FILES_MATCHING PATTERN "*.toml")
# ------------------------------------------------------------------------------------------------

if(ROCKDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The embedded default scenario (`rockdem run` with no file): the main job, a small hot cut.
set(ROCKDEM_DEFAULT_EXAMPLE examples/cut_small.toml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${ROCKDEM_DEFAULT_EXAMPLE} ROCKDEM_DEFAULT_CONFIG)
configure_file(cmake/default_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/scenarios/default_config.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ROCKDEM_DEFAULT_EXAMPLE})
