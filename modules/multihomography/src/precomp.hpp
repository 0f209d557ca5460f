// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// What every source file of the module includes.

#ifndef OPENCV_MULTIHOMOGRAPHY_PRECOMP_HPP
#define OPENCV_MULTIHOMOGRAPHY_PRECOMP_HPP

// Only public OpenCV headers: the module builds both inside OpenCV and against an installed one.
#include <opencv2/core.hpp>
#include "opencv2/multihomography.hpp"

#include <Eigen/Core>
#include <Eigen/Dense>

#include <vector>

#endif
