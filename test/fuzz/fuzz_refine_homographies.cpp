// This file is part of OpenCV project.
// It is subject to the license terms in the LICENSE file found in the top-level directory
// of this distribution and at http://opencv.org/license.html.

// libFuzzer target: arbitrary bytes decoded (fuzz_decode.hpp) into point sets, masks, initial
// homographies and parameters of cv::refineHomographies. A cv::Exception is a documented
// rejection; any other exception, a non-finite homography after a normal return or a wrong
// output count aborts. Build with -DMH_FUZZ=ON and clang (see test/fuzz/CMakeLists.txt).

#include "fuzz_decode.hpp"

#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    cv::setNumThreads(0);  // one thread: libFuzzer's own parallelism is -jobs/-workers
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const std::string failure = mhfuzz::checkFuzzInput(data, size);
    if (!failure.empty())
    {
        std::fprintf(stderr, "fuzz_refine_homographies: %s\n", failure.c_str());
        std::abort();
    }
    return 0;
}
