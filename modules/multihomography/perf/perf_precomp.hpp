// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Included first by every performance test (OpenCV's perf framework, opencv_ts).

#ifndef OPENCV_MULTIHOMOGRAPHY_PERF_PRECOMP_HPP
#define OPENCV_MULTIHOMOGRAPHY_PERF_PRECOMP_HPP

#include "opencv2/ts.hpp"
#include "opencv2/multihomography.hpp"

#endif
