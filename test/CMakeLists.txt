find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB MH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_multihomography ${MH_TEST_SOURCES})
target_include_directories(test_multihomography PRIVATE ${MH_MODULE_DIR}/src)
target_link_libraries(test_multihomography PRIVATE multihomography_objects GTest::gtest_main)
target_compile_definitions(test_multihomography PRIVATE
    MH_DATA_DIR="${PROJECT_SOURCE_DIR}/samples/data"
    MH_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
gtest_discover_tests(test_multihomography DISCOVERY_TIMEOUT 60)

# The C++ results that the Python tests compare cv2 with (test/run_all.sh runs it).
add_executable(write_cxx_reference ${CMAKE_CURRENT_SOURCE_DIR}/reference/write_cxx_reference.cpp)
target_link_libraries(write_cxx_reference PRIVATE opencv_multihomography)
