// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Reading and validating the input of the public functions.

#ifndef OPENCV_MULTIHOMOGRAPHY_INPUT_VALIDATION_HPP
#define OPENCV_MULTIHOMOGRAPHY_INPUT_VALIDATION_HPP

#include "types.hpp"

namespace cv { namespace multihomography { namespace detail {

//! One Nx2 / Nx1x2 CV_32S/CV_32F/CV_64F array (or vector of Point/Point2f/Point2d) of finite
//! points (converted to double) as a
//! 2 x N matrix; raises naming `name` otherwise.
Eigen::Matrix2Xd readPointArray(const Mat& m, const std::string& name);

//! The checked input of cv::refineHomographies.
struct RefineInput
{
    std::vector<PlanePoints> planes;      //!< each plane's inliers
    std::vector<Eigen::Matrix3d> initial; //!< the caller's homographies, empty when not used
};

/** Reads the per-plane point sets, checks every argument of cv::refineHomographies against the
method and the number of planes, keeps each plane's inliers, and reads the caller's homographies
when the method uses them: to start BUNDLE/ML (REFINE_HOMOGRAPHIES_START_INITIAL) or to give one
t for (8) (REFINE_HOMOGRAPHIES_INIT_INITIAL, n >= 3). Every failure raises cv::Exception
(StsBadArg, or StsBadSize/StsUnsupportedFormat for shapes and types) whose message starts with
the argument's name, e.g. "srcPoints[2]: ...". */
RefineInput readRefineInput(InputArrayOfArrays srcPoints, InputArrayOfArrays dstPoints,
                            InputArrayOfArrays masks, InputArrayOfArrays initialHomographies,
                            const RefineHomographiesParams& params);

//! Raises when a plane's points (in normalized coordinates) do not determine a homography.
void checkPlaneDetermined(double conditioning, int plane);

}}} // namespace cv::multihomography::detail

#endif
