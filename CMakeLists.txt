# Standalone build of the multihomography module against an installed OpenCV 4.x
# (Debian 12's 4.6 or newer). Inside OpenCV's own build the module is read through
# modules/multihomography/CMakeLists.txt instead (OPENCV_EXTRA_MODULES_PATH=<repo>/modules).
cmake_minimum_required(VERSION 3.16)
project(multihomography LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MULTIHOMOGRAPHY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MULTIHOMOGRAPHY_BUILD_SAMPLES "Build the sample programs" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for the library objects, tests and samples
# (scripts/sanitize.sh builds and runs the suite so).
option(MH_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
# libFuzzer targets test/fuzz (clang only; see test/fuzz/CMakeLists.txt), built with the
# sanitizers MH_FUZZ_SANITIZERS: "address,undefined" (the default), "address" (faster), or
# "none" (fastest, finds only crashes, hangs and failed checks).
option(MH_FUZZ "Build the libFuzzer targets fuzz_validation, _subspace, _refinement, _discovery"
       OFF)
set(MH_FUZZ_SANITIZERS "address,undefined" CACHE STRING
    "Sanitizers of the MH_FUZZ build: address,undefined, address or none")

if(MH_SANITIZE OR (MH_FUZZ AND MH_FUZZ_SANITIZERS STREQUAL "address,undefined"))
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
elseif(MH_FUZZ AND MH_FUZZ_SANITIZERS STREQUAL "address")
    add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address)
elseif(MH_FUZZ AND NOT MH_FUZZ_SANITIZERS STREQUAL "none")
    message(FATAL_ERROR "MH_FUZZ_SANITIZERS: expected address,undefined, address or none, got "
                        "'${MH_FUZZ_SANITIZERS}'")
endif()
if(MH_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "MH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
    endif()
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)

set(MH_MODULE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/modules/multihomography)
file(GLOB_RECURSE MH_SOURCES CONFIGURE_DEPENDS ${MH_MODULE_DIR}/src/*.cpp)

# The sources are compiled once; the shared library and the tests (which also reach the
# internal headers in src/) link the same objects.
add_library(multihomography_objects OBJECT ${MH_SOURCES})
set_target_properties(multihomography_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(multihomography_objects
    PUBLIC ${MH_MODULE_DIR}/include ${OpenCV_INCLUDE_DIRS}
    PRIVATE ${MH_MODULE_DIR}/src)
target_link_libraries(multihomography_objects
    PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Ceres::ceres)
target_compile_options(multihomography_objects PRIVATE -Wall -Wextra)
if(MH_FUZZ)
    target_compile_options(multihomography_objects PRIVATE -fsanitize=fuzzer-no-link)
endif()

add_library(opencv_multihomography SHARED)
target_link_libraries(opencv_multihomography PUBLIC multihomography_objects)

if(MULTIHOMOGRAPHY_BUILD_TESTS)
    enable_testing()
    add_subdirectory(test)
endif()
if(MULTIHOMOGRAPHY_BUILD_SAMPLES)
    add_subdirectory(samples)
endif()
if(MH_FUZZ)
    add_subdirectory(test/fuzz)
endif()
