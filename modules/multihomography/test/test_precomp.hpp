// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// Included first by every test: OpenCV's test framework (opencv_ts) inside an OpenCV build, plain
// GoogleTest with the same opencv_test namespace in the standalone build (Debian has no ts).

#ifndef OPENCV_MULTIHOMOGRAPHY_TEST_PRECOMP_HPP
#define OPENCV_MULTIHOMOGRAPHY_TEST_PRECOMP_HPP

#ifdef MH_STANDALONE_TESTS

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

//! What CV_TEST_MAIN does without OpenCV's test system: run every GoogleTest test.
#define CV_TEST_MAIN(resourcesubdir, ...)                                                         \
    int main(int argc, char** argv)                                                               \
    {                                                                                             \
        ::testing::InitGoogleTest(&argc, argv);                                                   \
        return RUN_ALL_TESTS();                                                                   \
    }

namespace opencv_test {
using namespace cv;
// As in opencv2/ts.hpp: these names must be qualified (cv:: or cvtest::) inside opencv_test, so
// that a test which compiles here also compiles against opencv_ts.
#define MH_TEST_GUARD_SYMBOL(name)                                                                \
    class required_namespace_specification_here_for_symbol_##name {};                             \
    using name = required_namespace_specification_here_for_symbol_##name;
MH_TEST_GUARD_SYMBOL(norm)
MH_TEST_GUARD_SYMBOL(add)
MH_TEST_GUARD_SYMBOL(multiply)
MH_TEST_GUARD_SYMBOL(divide)
MH_TEST_GUARD_SYMBOL(transpose)
MH_TEST_GUARD_SYMBOL(copyMakeBorder)
MH_TEST_GUARD_SYMBOL(filter2D)
MH_TEST_GUARD_SYMBOL(compare)
MH_TEST_GUARD_SYMBOL(minMaxIdx)
MH_TEST_GUARD_SYMBOL(threshold)
#undef MH_TEST_GUARD_SYMBOL
} // namespace opencv_test

#else

#include "opencv2/ts.hpp"

#endif

#include "opencv2/multihomography.hpp"
#include "opencv2/multihomography/opencv_compat.hpp"
#include "opencv2/multihomography/synthetic.hpp"

#endif
