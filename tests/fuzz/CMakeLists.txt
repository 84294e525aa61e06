# libFuzzer harnesses for every reader of outside input (configure with clang and -DEDWARDS_FUZZ=ON;
# see tests/fuzz/run.sh). Built against the library compiled with -fsanitize=fuzzer-no-link,address,undefined.
foreach(harness fuzz_scene fuzz_configuration fuzz_tracer_csv fuzz_checkpoint)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE edwards::edwards)
  target_include_directories(${harness} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
