// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// The test executable's entry point (opencv_test_multihomography, or the standalone suite).

#include "test_precomp.hpp"

CV_TEST_MAIN("")
