// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Reading and validating the input of the public functions.

#ifndef OPENCV_MULTIHOMOGRAPHY_INPUT_VALIDATION_HPP
#define OPENCV_MULTIHOMOGRAPHY_INPUT_VALIDATION_HPP

#include "types.hpp"

namespace cv { namespace multihomography { namespace detail {

/** Reads the per-plane point sets, checks every argument and keeps each plane's inliers.
Every failure raises cv::Exception (StsBadArg, or StsBadSize/StsUnsupportedFormat for shapes and
types) whose message starts with the argument's name, e.g. "srcPoints[2]: ...". */
std::vector<PlanePoints> readPlanes(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                                    InputArrayOfArrays masks,
                                    InputArrayOfArrays initialHomographies,
                                    double inlierThreshold);

//! One Nx2 / Nx1x2 CV_32S/CV_32F/CV_64F array (or vector of Point/Point2f/Point2d) of finite
//! points (converted to double) as a
//! 2 x N matrix; raises naming `name` otherwise.
Eigen::Matrix2Xd readPointArray(const Mat& m, const std::string& name);

//! The caller's initial homographies (one invertible 3x3 per plane), for
//! REFINE_HOMOGRAPHIES_START_INITIAL and REFINE_HOMOGRAPHIES_INIT_INITIAL.
std::vector<Eigen::Matrix3d> readInitialHomographies(InputArrayOfArrays initialHomographies,
                                                     int numPlanes);

//! Checks the fields of the parameters against the method and the number of planes.
void validateParams(const RefineHomographiesParams& params, int numPlanes);

//! Raises when a plane's points (in normalized coordinates) do not determine a homography.
void checkPlaneDetermined(double conditioning, int plane);

}}} // namespace cv::multihomography::detail

#endif
