# Read by OpenCV's build when this repository's modules/ folder is passed as
# OPENCV_EXTRA_MODULES_PATH. The standalone build is the repository's top-level CMakeLists.txt.
set(the_description "Joint refinement of the homographies of several planes over two views")

find_package(Ceres QUIET)
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Ceres_FOUND OR NOT TARGET Eigen3::Eigen)
    message(STATUS "multihomography: Ceres and Eigen3 are required, module disabled")
    ocv_module_disable(multihomography)
endif()

ocv_define_module(multihomography opencv_core opencv_calib3d WRAP python)
ocv_target_link_libraries(${the_module} PRIVATE Ceres::ceres Eigen3::Eigen)
