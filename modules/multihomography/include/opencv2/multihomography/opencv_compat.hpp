// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The one place where OpenCV 4 and 5 differ for code that uses this module: the headers of
// findHomography and of the feature detectors (the CMake side is the module's CMakeLists.txt).

#ifndef OPENCV_MULTIHOMOGRAPHY_OPENCV_COMPAT_HPP
#define OPENCV_MULTIHOMOGRAPHY_OPENCV_COMPAT_HPP

#include <opencv2/core/version.hpp>

// findHomography, perspectiveTransform: calib3d in 4.x; geometry in 5.x, where calib3d is split
// into geometry, calib and stereo. SIFT, ORB, BFMatcher: features2d in 4.x, features in 5.x, only
// where that module is on the include path (the module itself does not depend on it).
// OpenCV's Python header parser cannot evaluate __has_include and skips any condition that names
// __cplusplus: hence the defined(__cplusplus) in front of it.
#if CV_VERSION_MAJOR >= 5
#include <opencv2/geometry.hpp>
#if defined(__cplusplus) && __has_include(<opencv2/features.hpp>)
#include <opencv2/features.hpp>
#endif
#else
#include <opencv2/calib3d.hpp>
#if defined(__cplusplus) && __has_include(<opencv2/features2d.hpp>)
#include <opencv2/features2d.hpp>
#endif
#endif

#endif
