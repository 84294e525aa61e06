# edwards: statistical mechanics of jammed granular matter.
cmake_minimum_required(VERSION 3.20)
project(edwards VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# CMAKE_CXX_FLAGS_RELEASE is the user's (GCC's and clang's default is -O3 -DNDEBUG).
# -march=native changes Eigen's vectorisation and alignment, which code that includes the headers must
# share, so with this option it is part of the installed target's interface (README "Installing").
option(EDWARDS_NATIVE "Tune for this machine's CPU (-march=native, also for programs linking edwards::edwards)" OFF)
# AddressSanitizer and UndefinedBehaviorSanitizer on every target (tests/sanitize/run.sh builds with it).
option(EDWARDS_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
if(EDWARDS_SANITIZE)
  set(EDWARDS_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_compile_options(${EDWARDS_SANITIZE_FLAGS})
  add_link_options(${EDWARDS_SANITIZE_FLAGS})
endif()
# ThreadSanitizer on every target, for the threaded loops (tests/sanitize/run.sh tsan); it cannot be
# combined with AddressSanitizer.
option(EDWARDS_SANITIZE_THREAD "Build everything with -fsanitize=thread" OFF)
if(EDWARDS_SANITIZE_THREAD)
  if(EDWARDS_SANITIZE)
    message(FATAL_ERROR "EDWARDS_SANITIZE_THREAD and EDWARDS_SANITIZE cannot both be ON")
  endif()
  set(EDWARDS_SANITIZE_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
  add_compile_options(${EDWARDS_SANITIZE_FLAGS})
  add_link_options(${EDWARDS_SANITIZE_FLAGS})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint archives
# MPI (Open MPI from Debian): replicas, rungs and shear runs distributed over ranks. AUTO uses it when
# found; a build without it runs on one rank and refuses mpirun -np > 1 with a message.
set(EDWARDS_MPI AUTO CACHE STRING "Distribute jobs over MPI ranks: AUTO, ON or OFF")
set_property(CACHE EDWARDS_MPI PROPERTY STRINGS AUTO ON OFF)
set(EDWARDS_WITH_MPI OFF)
if(NOT EDWARDS_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)
  if(EDWARDS_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(EDWARDS_WITH_MPI ON)
  endif()
endif()
message(STATUS "edwards: MPI ${EDWARDS_WITH_MPI}")

# Engine version and git hash, recorded in every summary.json: the header is rewritten at every build
# (cmake/GitHash.cmake; only when the hash changes), so it names the commit the binary was built from,
# not the one the build tree was configured at.
set(EDWARDS_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/edwards/core/Version.hpp)
set(EDWARDS_GIT_HASH_ARGS -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
  -DIN=${CMAKE_CURRENT_SOURCE_DIR}/include/edwards/core/Version.hpp.in
  -DOUT=${EDWARDS_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${EDWARDS_GIT_HASH_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitHash.cmake)
add_custom_target(edwards_version
  COMMAND ${CMAKE_COMMAND} ${EDWARDS_GIT_HASH_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/GitHash.cmake
  BYPRODUCTS ${EDWARDS_VERSION_HEADER}
  COMMENT "edwards: git hash into Version.hpp" VERBATIM)

# The library: everything under src/ except the command-line front end.
file(GLOB_RECURSE EDWARDS_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER EDWARDS_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(edwards STATIC ${EDWARDS_LIB_SOURCES})
add_library(edwards::edwards ALIAS edwards)
add_dependencies(edwards edwards_version)
target_compile_features(edwards PUBLIC cxx_std_20)  # the headers are C++20, for consumers too
target_include_directories(edwards PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# HDF5 by path, as FindHDF5 reports it; the installed package links the same paths through
# edwards::hdf5 (cmake/edwardsConfig.cmake.in says why not FindHDF5).
target_include_directories(edwards SYSTEM PUBLIC "$<BUILD_INTERFACE:${HDF5_INCLUDE_DIRS}>")
target_link_libraries(edwards PUBLIC Eigen3::Eigen GSL::gsl NLopt::nlopt
  "$<BUILD_INTERFACE:${HDF5_C_LIBRARIES}>" $<INSTALL_INTERFACE:edwards::hdf5> tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json Threads::Threads ZLIB::ZLIB)
if(EDWARDS_WITH_MPI)
  # Only src/core/Ranks.cpp includes mpi.h; the public headers do not.
  set_source_files_properties(src/core/Ranks.cpp PROPERTIES COMPILE_DEFINITIONS EDWARDS_HAVE_MPI)
  target_link_libraries(edwards PUBLIC MPI::MPI_CXX)
endif()
# The project's own flags: every target of this build (library, CLI, tests) is compiled with them,
# a program linking the installed edwards::edwards is not. -fno-math-errno lets sqrt compile to one
# instruction (the engine never reads errno).
target_compile_options(edwards PUBLIC "$<BUILD_INTERFACE:-Wall;-Wextra;-fno-math-errno>")
if(EDWARDS_NATIVE)
  target_compile_options(edwards PUBLIC -march=native)
endif()

file(GLOB EDWARDS_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(edwards_cli ${EDWARDS_CLI_SOURCES})
set_target_properties(edwards_cli PROPERTIES OUTPUT_NAME edwards)
target_link_libraries(edwards_cli PRIVATE edwards::edwards CLI11::CLI11)
# `edwards plot` runs scripts/edwards_plot.py: from <prefix>/share/edwards when installed, else from here.
target_compile_definitions(edwards_cli PRIVATE
  EDWARDS_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/scripts/edwards_plot.py")
install(PROGRAMS scripts/edwards_plot.py DESTINATION share/edwards)
install(DIRECTORY scripts/edwards_figures DESTINATION share/edwards PATTERN "__pycache__" EXCLUDE)

# cmake --install: the executable, the headers and the CMake package (find_package(edwards)).
include(cmake/EdwardsInstall.cmake)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Fuzz harnesses (clang only; tests/fuzz/run.sh configures and runs them).
option(EDWARDS_FUZZ "Build the libFuzzer harnesses of tests/fuzz" OFF)
if(EDWARDS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Benchmarks: built on demand (`cmake --build build --target bench`), never run by ctest.
add_subdirectory(tests/bench EXCLUDE_FROM_ALL)
