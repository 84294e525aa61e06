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
