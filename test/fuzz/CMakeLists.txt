# libFuzzer target of cv::refineHomographies (top-level option MH_FUZZ, clang only). The
# top-level CMakeLists.txt compiles the library objects with -fsanitize=fuzzer-no-link and
# ASan + UBSan in this configuration.
add_executable(fuzz_refine_homographies ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_refine_homographies.cpp)
target_link_libraries(fuzz_refine_homographies PRIVATE multihomography_objects)
target_compile_options(fuzz_refine_homographies PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_refine_homographies PRIVATE -fsanitize=fuzzer)
