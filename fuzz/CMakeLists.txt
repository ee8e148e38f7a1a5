# libFuzzer targets (issue 20; docs/robustness.md "Fuzzing"): needs clang. The code under test
# (mca_core, mca_results) gets libFuzzer's coverage instrumentation; with the asan preset it is
# built with AddressSanitizer and UndefinedBehaviorSanitizer as well. scripts/fuzz.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MCA_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
endif()
target_compile_options(mca_core PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(mca_results PRIVATE -fsanitize=fuzzer-no-link)

add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE mca_core)
add_executable(fuzz_results fuzz_results.cpp)
target_link_libraries(fuzz_results PRIVATE mca_results)
foreach(t fuzz_scene fuzz_results)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  mca_set_warnings(${t})
endforeach()
