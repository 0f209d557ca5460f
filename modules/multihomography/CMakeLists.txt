# Read by OpenCV's build when this repository's modules/ folder is passed as
# OPENCV_EXTRA_MODULES_PATH. The standalone build is the repository's top-level CMakeLists.txt.
set(the_description "Joint refinement of the homographies of several planes over two views")

# What differs between OpenCV 4 and 5 for this module is the home of findHomography: calib3d in
# 4.x, geometry in 5.x (calib3d is split into geometry, calib and stereo). The C++ side of the
# same difference is include/opencv2/multihomography/detail/opencv_compat.hpp.
if(OPENCV_VERSION VERSION_GREATER_EQUAL "5.0.0")
    set(MH_GEOMETRY_MODULE opencv_geometry)
else()
    set(MH_GEOMETRY_MODULE opencv_calib3d)
endif()

# A module whose dependency is missing would otherwise be dropped silently at OpenCV's
# configure step: fail instead, unless the user turned the module off.
set(MH_MISSING "")
find_package(Ceres QUIET)
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Ceres_FOUND)
    list(APPEND MH_MISSING "Ceres (Debian: libceres-dev)")
endif()
if(NOT TARGET Eigen3::Eigen)
    list(APPEND MH_MISSING "Eigen3 >= 3.3 (Debian: libeigen3-dev)")
endif()
if(NOT DEFINED OPENCV_MODULE_${MH_GEOMETRY_MODULE}_LOCATION
   OR (DEFINED BUILD_${MH_GEOMETRY_MODULE} AND NOT BUILD_${MH_GEOMETRY_MODULE}))
    list(APPEND MH_MISSING
         "the OpenCV module ${MH_GEOMETRY_MODULE} (not built in this configuration)")
endif()
if(MH_MISSING AND NOT (DEFINED BUILD_opencv_multihomography AND NOT BUILD_opencv_multihomography))
    message(FATAL_ERROR "multihomography needs ${MH_MISSING}; "
                        "or configure with -DBUILD_opencv_multihomography=OFF")
elseif(MH_MISSING)
    ocv_module_disable(multihomography)
endif()

ocv_define_module(multihomography opencv_core ${MH_GEOMETRY_MODULE} WRAP python)
ocv_target_link_libraries(${the_module} PRIVATE Ceres::ceres Eigen3::Eigen)
# The sources in src/<subsystem>/ include the module's internal headers by their path under src/.
target_include_directories(${the_module} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)

# The accuracy tests also exercise internal functions (src/*.hpp), as the standalone build does:
# export them, and give the test target the internal headers, Eigen and Ceres.
if(TARGET opencv_test_multihomography)
    target_compile_options(${the_module} PRIVATE -fvisibility=default)
    target_include_directories(opencv_test_multihomography PRIVATE
        ${CMAKE_CURRENT_LIST_DIR}/src ${CMAKE_CURRENT_LIST_DIR}/../../test)
    target_link_libraries(opencv_test_multihomography PRIVATE Ceres::ceres Eigen3::Eigen)
endif()
# Both read the repository's bundled data (samples/data); the perf tests also the benchmark scenes.
foreach(mh_target opencv_test_multihomography opencv_perf_multihomography)
    if(TARGET ${mh_target})
        target_compile_definitions(${mh_target} PRIVATE
            MH_DATA_DIR="${CMAKE_CURRENT_LIST_DIR}/../../samples/data")
    endif()
endforeach()
