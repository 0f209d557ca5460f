# The standalone build's tests: the module's own suite (modules/multihomography/test, the same
# sources OpenCV's build compiles into opencv_test_multihomography) on plain GoogleTest, and the
# repository's checks (the fuzz corpus replay, the C++ reference outputs for the Python tests).
find_package(GTest REQUIRED)
include(GoogleTest)

set(MH_TEST_DIR ${MH_MODULE_DIR}/test)
file(GLOB MH_TEST_SOURCES CONFIGURE_DEPENDS ${MH_TEST_DIR}/*.cpp)
add_executable(test_multihomography ${MH_TEST_SOURCES})
target_include_directories(test_multihomography PRIVATE ${MH_TEST_DIR} ${MH_MODULE_DIR}/src)
target_link_libraries(test_multihomography PRIVATE multihomography_objects GTest::gtest)
target_compile_definitions(test_multihomography PRIVATE
    MH_STANDALONE_TESTS MH_DATA_DIR="${PROJECT_SOURCE_DIR}/samples/data")
gtest_discover_tests(test_multihomography DISCOVERY_TIMEOUT 60)

add_executable(test_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/test_fuzz_corpus.cpp)
target_include_directories(test_fuzz_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${MH_MODULE_DIR}/src)
target_link_libraries(test_fuzz_corpus PRIVATE multihomography_objects GTest::gtest_main)
target_compile_definitions(test_fuzz_corpus PRIVATE
    MH_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
gtest_discover_tests(test_fuzz_corpus DISCOVERY_TIMEOUT 60)

# The C++ results that the Python tests compare cv2 with (test/run_all.sh runs it).
add_executable(write_cxx_reference ${CMAKE_CURRENT_SOURCE_DIR}/reference/write_cxx_reference.cpp)
target_link_libraries(write_cxx_reference PRIVATE opencv_multihomography)
