# libFuzzer targets (top-level option MH_FUZZ, clang only), one per mhfuzz::Target of
# fuzz_decode.hpp: fuzz_validation, fuzz_subspace, fuzz_refinement, fuzz_discovery. The
# top-level CMakeLists.txt compiles the library objects with -fsanitize=fuzzer-no-link and the
# sanitizers of MH_FUZZ_SANITIZERS in this configuration.
foreach(target validation subspace refinement discovery)
    string(TOUPPER ${target} upper)
    add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_target.cpp)
    target_include_directories(fuzz_${target} PRIVATE ${MH_MODULE_DIR}/src)
    target_link_libraries(fuzz_${target} PRIVATE multihomography_objects)
    target_compile_definitions(fuzz_${target} PRIVATE MH_FUZZ_TARGET=TARGET_${upper})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
