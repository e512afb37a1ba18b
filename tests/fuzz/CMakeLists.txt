# The libFuzzer target; only in a clang build with LOOKOUT_FUZZ=ON (scripts/test makes
# one together with the sanitizer build).
add_executable(request_parsers_fuzz request_parsers_fuzz.cpp)
target_link_libraries(request_parsers_fuzz PRIVATE lookout::api lookout_options)
target_compile_options(request_parsers_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(request_parsers_fuzz PRIVATE -fsanitize=fuzzer)
