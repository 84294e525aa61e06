# One Catch2 executable per test folder; every TEST_CASE becomes a ctest test.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(edwards_catch_main STATIC catch_main.cpp)
target_link_libraries(edwards_catch_main PUBLIC Catch2::Catch2)

function(edwards_test_folder name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(sources)
    add_executable(test_${name} ${sources})
    target_link_libraries(test_${name} PRIVATE edwards::edwards edwards_catch_main)
    target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
    target_compile_definitions(test_${name} PRIVATE
      EDWARDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EDWARDS_CLI="$<TARGET_FILE:edwards_cli>")
    add_dependencies(test_${name} edwards_cli)
    catch_discover_tests(test_${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
  endif()
endfunction()

file(GLOB unit_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(area ${unit_areas})
  if(IS_DIRECTORY ${area})
    get_filename_component(area_name ${area} NAME)
    edwards_test_folder(unit_${area_name} ${area})
  endif()
endforeach()
edwards_test_folder(physics ${CMAKE_CURRENT_SOURCE_DIR}/physics)
edwards_test_folder(stability ${CMAKE_CURRENT_SOURCE_DIR}/stability)

# run.h5 read back by the field's readers (Debian's python3-h5py and python3-mdanalysis through
# /usr/bin/python3); the script exits 77, reported as skipped, if the modules are missing.
add_test(NAME python:h5md_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_h5md_readers.py
                 $<TARGET_FILE:edwards_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_h5md)
set_tests_properties(python:h5md_readers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# cmake --install into a fresh prefix and a small project built against it with find_package(edwards);
# in a sanitized build the consumer gets the same instrumentation, which the static library needs.
string(REPLACE ";" " " consumer_flags "${CMAKE_CXX_FLAGS};${EDWARDS_SANITIZE_FLAGS}")
add_test(NAME install:find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test -DCXX=${CMAKE_CXX_COMPILER}
                 -DGENERATOR=${CMAKE_GENERATOR} "-DCXX_FLAGS=${consumer_flags}" -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install:find_package PROPERTIES TIMEOUT 300)

# `edwards plot` on small runs of every protocol, headless (Debian's python3-matplotlib and python3-h5py
# through /usr/bin/python3): each figure written or reported skipped; exits 77 (skipped) without them.
add_test(NAME python:plot
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot.py
                 $<TARGET_FILE:edwards_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_plot)
set_tests_properties(python:plot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# scripts/calibrate_errors.py table (the error-bar calibration's tables) on hand-made campaigns: ratios and
# coverage against values worked out by hand, --pool over two campaigns, a seed in both refused.
add_test(NAME python:calibrate_errors_table
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_calibrate_errors.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/python_calibrate)
set_tests_properties(python:calibrate_errors_table PROPERTIES TIMEOUT 60)

# Two MPI ranks against one (README "Ranks (MPI)"): shear, anneal, enumerate and exchange scenes give identical
# summaries and run.h5 datasets; an input error stops both ranks; --resume is refused on two ranks.
if(EDWARDS_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi:two_ranks
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_mpi_ranks.py ${MPIEXEC_EXECUTABLE}
                   $<TARGET_FILE:edwards_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_ranks)
  set_tests_properties(mpi:two_ranks PROPERTIES TIMEOUT 600 PROCESSORS 2)
endif()
# A build without MPI refuses to be one of several ranks (what mpirun's environment tells it): exit code 2
# and the message.
if(NOT EDWARDS_WITH_MPI)
  add_test(NAME cli:ranks_without_mpi
           COMMAND sh -c "out=$(OMPI_COMM_WORLD_SIZE=2 \"$0\" run \"$1\" --out \"$2\" 2>&1); rc=$?; echo \"$out\"; \
                          [ $rc -eq 2 ] && echo \"$out\" | grep -q 'built without MPI, but was started as one of 2 ranks'"
                   $<TARGET_FILE:edwards_cli> ${PROJECT_SOURCE_DIR}/protocols/prepare.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/ranks_without_mpi)
endif()
