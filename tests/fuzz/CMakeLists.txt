# libFuzzer targets (BARN_BUILD_FUZZERS=ON, clang): `make fuzz` builds and runs them.
add_executable(request_handlers_fuzzer request_handlers_fuzzer.cc)
target_link_libraries(request_handlers_fuzzer PRIVATE barn_server)
target_link_options(request_handlers_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(request_handlers_fuzzer PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
