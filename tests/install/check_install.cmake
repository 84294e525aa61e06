# ctest install:find_package: install the build into a fresh prefix, then configure, build and run
# tests/install/consumer against it. Variables: BUILD_DIR, SOURCE_DIR, WORK, CXX, GENERATOR,
# CXX_FLAGS (the consumer's compile and link flags).
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/edwards include/edwards/contact/HertzNormal.hpp include/edwards/core/Version.hpp
          lib/cmake/edwards/edwardsConfig.cmake lib/cmake/edwards/edwardsConfigVersion.cmake
          lib/cmake/edwards/edwardsTargets.cmake lib/libedwards.a)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not place ${f} under ${prefix}")
  endif()
endforeach()
file(READ ${prefix}/lib/cmake/edwards/edwardsTargets.cmake targets)
if(targets MATCHES "${SOURCE_DIR}|${BUILD_DIR}")
  message(FATAL_ERROR "the installed package refers to the source or build tree")
endif()

run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK}/consumer
    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer)
run("running the consumer" ${WORK}/consumer/consumer)
message(STATUS "${last_output}")
run("the installed edwards --version" ${prefix}/bin/edwards --version)
if(NOT last_output MATCHES "^edwards [0-9]")
  message(FATAL_ERROR "the installed edwards --version printed '${last_output}'")
endif()
message(STATUS "${last_output}")
