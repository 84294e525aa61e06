# A program outside the project that uses the installed library through find_package(edwards).
cmake_minimum_required(VERSION 3.20)
project(edwards_consumer LANGUAGES CXX)
find_package(edwards 0.1 REQUIRED)
# The project's warnings and -fno-math-errno are its own: they must not reach a consumer.
get_target_property(edwards_options edwards::edwards INTERFACE_COMPILE_OPTIONS)
if(edwards_options MATCHES "-Wall|-Wextra|-fno-math-errno")
  message(FATAL_ERROR "edwards::edwards passes the project's own flags on: ${edwards_options}")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE edwards::edwards)
