# libFuzzer harnesses (docs/fuzzing.md). Built only with -DUVTRACK_BUILD_FUZZERS=ON and clang, in a
# build folder of their own whose CMAKE_CXX_FLAGS instrument the library
# (-fsanitize=fuzzer-no-link,address,undefined; `make fuzz` configures build-fuzz/ that way). Each
# harness links libFuzzer's main (-fsanitize=fuzzer).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "UVTRACK_BUILD_FUZZERS needs clang (libFuzzer); configure with CXX=clang++-14")
endif()

add_library(uvtrack_fuzz_entries STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_entries.cpp)
target_include_directories(uvtrack_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uvtrack_fuzz_entries PUBLIC uvtrack::uvtrack PRIVATE uvtrack_warnings)

set(UVTRACK_FUZZERS scenario vehicle set_override log_csv)
foreach(name IN LISTS UVTRACK_FUZZERS)
  add_executable(${name}_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE uvtrack_fuzz_entries uvtrack_warnings)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(uvtrack_fuzzers DEPENDS scenario_fuzzer vehicle_fuzzer set_override_fuzzer log_csv_fuzzer)
